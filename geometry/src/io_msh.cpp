// Gmsh MSH 4.1, ASCII. Patch p is the surface entity and physical group p + 1, region r
// the volume entity and physical group r + 1 (physical tags must be positive). Nodes are
// classified on the entity of their first boundary triangle, else of their first tet.
// Element blocks follow runs of equal patch / region, so element order is kept exactly.
// Polylines (TetMesh::lines) are curve entities and dimension-1 physical groups of line
// elements, after the tets.
#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

// Gmsh's 10-node tet: nodes 4..9 on edges 0-1, 1-2, 2-0, 3-0, 3-2, 3-1, as TET_EDGES indices.
constexpr int GMSH_TET10_EDGES[6] = {0, 3, 1, 2, 5, 4};

using io_detail::TextReader;

struct EntityKey {
  int dim;
  Index tag;
  bool operator<(const EntityKey& o) const { return dim != o.dim ? dim < o.dim : tag < o.tag; }
};

std::vector<Index> sorted_unique(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

void write_bbox(io_detail::FileWriter& out, const Box3& b) {
  out << b.min.x << ' ' << b.min.y << ' ' << b.min.z << ' ' << b.max.x << ' ' << b.max.y << ' ' << b.max.z;
}

// Skips lines up to and including "$End<section>".
void skip_section(TextReader& in, std::string_view section) {
  const std::string end = "$End" + std::string(section.substr(1));
  for (;;) {
    const std::string_view t = in.next();
    if (t.empty()) in.fail("missing " + end);
    if (t == end) return;
  }
}

void expect_end(TextReader& in, std::string_view section) {
  const std::string end = "$End" + std::string(section.substr(1));
  const std::string_view t = in.expect(end);
  if (t != end) in.fail("expected " + end + ", got " + io_detail::quoted(t));
}

}  // namespace

void write_msh(const TetMesh& mesh, const std::filesystem::path& path) {
  if (mesh.tets.empty()) throw Error(ErrorCode::InvalidMesh, path.string() + ": the mesh has no tetrahedra");
  const auto& P = mesh.points;
  const std::vector<Index> patches = sorted_unique(mesh.boundary_patch);
  const std::vector<Index> regions = sorted_unique(mesh.region);

  // Classify nodes and compute entity boxes.
  std::vector<EntityKey> node_entity(P.size(), EntityKey{-1, 0});
  std::map<EntityKey, Box3> boxes;
  for (std::size_t t = 0; t < mesh.boundary.size(); ++t) {
    const EntityKey e{2, mesh.boundary_patch[t] + 1};
    for (Index v : mesh.boundary[t]) {
      if (node_entity[v].dim < 0) node_entity[v] = e;
      boxes[e].extend(P[v]);
    }
  }
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const EntityKey e{3, mesh.region[t] + 1};
    for (Index v : mesh.tets[t]) {
      if (node_entity[v].dim < 0) node_entity[v] = e;
      boxes[e].extend(P[v]);
    }
  }
  const EntityKey first_volume{3, mesh.region[0] + 1};
  for (auto& e : node_entity)
    if (e.dim < 0) e = first_volume;
  std::map<EntityKey, std::vector<Index>> entity_nodes;
  for (std::size_t v = 0; v < P.size(); ++v) entity_nodes[node_entity[v]].push_back(static_cast<Index>(v));

  io_detail::FileWriter out(path);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::size_t nb_lines = mesh.lines.size();
  // The tets touching each line (a crack front's ring) form volume entities of their own,
  // in the region's physical group and in the group <line>_elements: ring[t] is the first
  // line the tet touches, or -1. Entity tags: region + 1 for the rest, then one per
  // (region, line); physical tags of the line groups follow the regions'.
  std::vector<int> ring(mesh.tets.size(), -1);
  {
    std::vector<int> on_line(P.size(), -1);
    for (std::size_t l = nb_lines; l-- > 0;)
      for (Index v : mesh.lines[l].points) on_line[v] = static_cast<int>(l);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
      for (Index v : mesh.tets[t])
        if (on_line[v] >= 0 && (ring[t] < 0 || on_line[v] < ring[t])) ring[t] = on_line[v];
  }
  const Index nb_regions = regions.empty() ? 0 : regions.back() + 1;
  auto volume_entity = [&](Index r, int l) {
    return l < 0 ? r + 1 : nb_regions + 1 + r * static_cast<Index>(nb_lines) + l;
  };
  auto line_group = [&](int l) { return nb_regions + 1 + l; };
  std::set<std::pair<Index, int>> ring_entities;
  std::vector<char> line_used(nb_lines, 0);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    if (ring[t] >= 0) {
      ring_entities.insert({mesh.region[t], ring[t]});
      line_used[ring[t]] = 1;
    }
  const std::size_t used_lines = static_cast<std::size_t>(std::count(line_used.begin(), line_used.end(), 1));
  out << "$PhysicalNames\n" << nb_lines + patches.size() + regions.size() + used_lines << '\n';
  for (std::size_t l = 0; l < nb_lines; ++l) out << "1 " << l + 1 << " \"" << mesh.lines[l].name << "\"\n";
  for (Index p : patches) out << "2 " << p + 1 << " \"" << patch_name(mesh.patch_names, p, "patch") << "\"\n";
  for (Index r : regions) out << "3 " << r + 1 << " \"" << patch_name(mesh.region_names, r, "region") << "\"\n";
  for (std::size_t l = 0; l < nb_lines; ++l)
    if (line_used[l]) out << "3 " << line_group(static_cast<int>(l)) << " \"" << mesh.lines[l].name << "_elements\"\n";
  out << "$EndPhysicalNames\n";
  out << "$Entities\n0 " << nb_lines << ' ' << patches.size() << ' ' << regions.size() + ring_entities.size() << '\n';
  for (std::size_t l = 0; l < nb_lines; ++l) {
    Box3 box;
    for (Index v : mesh.lines[l].points) box.extend(P[v]);
    out << l + 1 << ' ';
    write_bbox(out, box);
    out << " 1 " << l + 1 << " 0\n";
  }
  for (Index p : patches) {
    out << p + 1 << ' ';
    write_bbox(out, boxes[{2, p + 1}]);
    out << " 1 " << p + 1 << " 0\n";
  }
  for (Index r : regions) {
    out << r + 1 << ' ';
    write_bbox(out, boxes[{3, r + 1}]);
    out << " 1 " << r + 1 << " 0\n";
  }
  for (const auto& [r, l] : ring_entities) {
    out << volume_entity(r, l) << ' ';
    write_bbox(out, boxes[{3, r + 1}]);
    out << " 2 " << r + 1 << ' ' << line_group(l) << " 0\n";
  }
  out << "$EndEntities\n";

  out << "$Nodes\n" << entity_nodes.size() << ' ' << P.size() << " 1 " << P.size() << '\n';
  for (const auto& [e, nodes] : entity_nodes) {
    out << e.dim << ' ' << e.tag << " 0 " << nodes.size() << '\n';
    for (Index v : nodes) out << v + 1 << '\n';
    for (Index v : nodes) out << P[v].x << ' ' << P[v].y << ' ' << P[v].z << '\n';
  }
  out << "$EndNodes\n";

  // Element blocks: runs of equal patch, then runs of equal region.
  std::vector<std::pair<std::size_t, std::size_t>> tri_runs, tet_runs;
  for (std::size_t t = 0; t < mesh.boundary.size();) {
    std::size_t e = t;
    while (e < mesh.boundary.size() && mesh.boundary_patch[e] == mesh.boundary_patch[t]) ++e;
    tri_runs.push_back({t, e});
    t = e;
  }
  for (std::size_t t = 0; t < mesh.tets.size();) {
    std::size_t e = t;
    while (e < mesh.tets.size() && mesh.region[e] == mesh.region[t] && ring[e] == ring[t]) ++e;
    tet_runs.push_back({t, e});
    t = e;
  }
  std::size_t nb_segments = 0;
  auto segments = [](const PolyLine& l) {
    return l.points.size() < 2 ? std::size_t{0} : l.points.size() - (l.closed ? 0 : 1);
  };
  for (const PolyLine& l : mesh.lines) nb_segments += segments(l);
  const std::size_t nb_elements = mesh.boundary.size() + mesh.tets.size() + nb_segments;
  out << "$Elements\n"
      << tri_runs.size() + tet_runs.size() + nb_lines << ' ' << nb_elements << " 1 " << nb_elements << '\n';
  std::int64_t tag = 1;
  const bool quadratic = mesh.quadratic();
  for (const auto& [b, e] : tri_runs) {
    out << "2 " << mesh.boundary_patch[b] + 1 << (quadratic ? " 9 " : " 2 ") << e - b << '\n';
    for (std::size_t t = b; t < e; ++t) {
      const Triangle& f = mesh.boundary[t];
      out << tag++ << ' ' << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1;
      if (quadratic)
        for (Index v : mesh.boundary_edge_points[t]) out << ' ' << v + 1;
      out << '\n';
    }
  }
  for (const auto& [b, e] : tet_runs) {
    out << "3 " << volume_entity(mesh.region[b], ring[b]) << (quadratic ? " 11 " : " 4 ") << e - b << '\n';
    for (std::size_t t = b; t < e; ++t) {
      const Tet& k = mesh.tets[t];
      out << tag++ << ' ' << k[0] + 1 << ' ' << k[1] + 1 << ' ' << k[2] + 1 << ' ' << k[3] + 1;
      if (quadratic)
        for (int edge : GMSH_TET10_EDGES) out << ' ' << mesh.edge_points[t][edge] + 1;
      out << '\n';
    }
  }
  for (std::size_t l = 0; l < nb_lines; ++l) {
    const PolyLine& line = mesh.lines[l];
    const std::size_t n = segments(line);
    out << "1 " << l + 1 << " 1 " << n << '\n';
    for (std::size_t k = 0; k < n; ++k)
      out << tag++ << ' ' << line.points[k] + 1 << ' ' << line.points[(k + 1) % line.points.size()] + 1 << '\n';
  }
  out << "$EndElements\n";
  out.commit();
}

TetMesh read_msh(const std::filesystem::path& path) {
  std::string text = io_detail::read_file(path);
  if (text.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": empty file");
  TextReader in(path, std::move(text), '\0');
  TetMesh mesh;
  std::map<std::pair<int, Index>, std::string> physical_names;       // (dim, tag) -> name
  std::map<EntityKey, Index> entity_physical;                        // entity -> first physical tag
  std::unordered_map<std::int64_t, Index> node_index;                // node tag -> point id
  std::map<Index, std::vector<std::array<Index, 2>>> line_segments;  // curve id -> its segments, in order
  bool have_format = false, have_nodes = false;
  int tet_order = 0;

  auto id_of_entity = [&](int dim, Index tag) {
    const auto it = entity_physical.find({dim, tag});
    return (it != entity_physical.end() ? it->second : tag) - 1;
  };

  for (;;) {
    const std::string_view section = in.next();
    if (section.empty()) break;
    if (section.front() != '$') in.fail("expected a section header like $Nodes, got " + io_detail::quoted(section));
    if (section == "$MeshFormat") {
      const std::string_view version = in.expect("the format version");
      const std::int64_t file_type = in.expect_int("the file type");
      in.expect_int("the data size");
      if (version != "4.1")
        throw Error(ErrorCode::UnsupportedFormat, path.string() + ":" + std::to_string(in.line()) + ": MSH version " +
                                                      std::string(version) +
                                                      " is not supported (only 4.1; gmsh -format msh41 converts)");
      if (file_type != 0)
        throw Error(ErrorCode::UnsupportedFormat,
                    path.string() + ":" + std::to_string(in.line()) + ": binary MSH is not supported, only ASCII");
      expect_end(in, section);
      have_format = true;
    } else if (!have_format) {
      in.fail("the file must start with $MeshFormat");
    } else if (section == "$PhysicalNames") {
      const std::int64_t n = in.expect_int_in("the physical name count", 0, INT32_MAX);
      for (std::int64_t k = 0; k < n; ++k) {
        const int dim = static_cast<int>(in.expect_int_in("the physical group dimension", 0, 3));
        const Index tag = static_cast<Index>(in.expect_int_in("the physical tag", 1, INT32_MAX));
        std::string name(in.rest_of_line());
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
        physical_names[{dim, tag}] = name;
      }
      expect_end(in, section);
    } else if (section == "$Entities") {
      std::int64_t counts[4];
      for (auto& c : counts) c = in.expect_int_in("an entity count", 0, INT32_MAX);
      for (int dim = 0; dim < 4; ++dim) {
        for (std::int64_t k = 0; k < counts[dim]; ++k) {
          const Index tag = static_cast<Index>(in.expect_int("the entity tag"));
          for (int c = 0; c < (dim == 0 ? 3 : 6); ++c) in.expect_double("the entity bounding box");
          const std::int64_t nphys = in.expect_int_in("the physical tag count", 0, INT32_MAX);
          for (std::int64_t j = 0; j < nphys; ++j) {
            const Index phys = static_cast<Index>(in.expect_int("a physical tag"));
            if (j == 0) entity_physical[{dim, tag}] = std::abs(phys);
          }
          if (dim > 0) {
            const std::int64_t nb = in.expect_int_in("the bounding entity count", 0, INT32_MAX);
            for (std::int64_t j = 0; j < nb; ++j) in.expect_int("a bounding entity tag");
          }
        }
      }
      expect_end(in, section);
    } else if (section == "$Nodes") {
      const std::int64_t blocks = in.expect_int_in("the node block count", 0, INT32_MAX);
      const std::int64_t total = in.expect_int_in("the node count", 0, INT32_MAX);
      in.expect_int("the minimum node tag");
      in.expect_int("the maximum node tag");
      std::vector<std::pair<std::int64_t, Vec3>> nodes;
      nodes.reserve(in.room_for(total, 8));  // "1\n0 0 0\n"
      for (std::int64_t b = 0; b < blocks; ++b) {
        in.expect_int_in("the block entity dimension", 0, 3);
        in.expect_int("the block entity tag");
        const std::int64_t parametric = in.expect_int_in("the parametric flag", 0, 1);
        const std::int64_t n = in.expect_int_in("the block node count", 0, total);
        const std::size_t first = nodes.size();
        for (std::int64_t k = 0; k < n; ++k) nodes.push_back({in.expect_int_in("a node tag", 1, INT64_MAX), {}});
        for (std::int64_t k = 0; k < n; ++k) {
          const std::int64_t tag = nodes[first + k].first;
          nodes[first + k].second = in.expect_point("node " + std::to_string(tag));
          if (parametric) in.skip_line();
        }
      }
      if (static_cast<std::int64_t>(nodes.size()) != total)
        in.fail("$Nodes declares " + std::to_string(total) + " nodes but its blocks hold " +
                std::to_string(nodes.size()));
      std::stable_sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [tag, p] : nodes) {
        if (!node_index.emplace(tag, mesh.nb_points()).second)
          in.fail("node tag " + std::to_string(tag) + " appears twice");
        mesh.points.push_back(p);
      }
      expect_end(in, section);
      have_nodes = true;
    } else if (section == "$Elements") {
      if (!have_nodes) in.fail("$Elements before $Nodes");
      const std::int64_t blocks = in.expect_int_in("the element block count", 0, INT32_MAX);
      const std::int64_t total = in.expect_int_in("the element count", 0, INT64_MAX);
      in.expect_int("the minimum element tag");
      in.expect_int("the maximum element tag");
      std::int64_t seen = 0;
      for (std::int64_t b = 0; b < blocks; ++b) {
        const int dim = static_cast<int>(in.expect_int_in("the block entity dimension", 0, 3));
        const Index entity = static_cast<Index>(in.expect_int("the block entity tag"));
        const std::int64_t type = in.expect_int("the element type");
        const std::int64_t n = in.expect_int_in("the block element count", 0, total);
        int nodes_per;
        switch (type) {
          case 15:
            nodes_per = 1;
            break;  // point
          case 1:
            nodes_per = 2;
            break;  // line
          case 2:
            nodes_per = 3;
            break;  // triangle
          case 4:
            nodes_per = 4;
            break;  // tetrahedron
          case 9:
            nodes_per = 6;
            break;  // 6-node triangle
          case 11:
            nodes_per = 10;
            break;  // 10-node tetrahedron
          default:
            in.fail("element type " + std::to_string(type) +
                    " is not supported (points, lines, 3- and 6-node triangles, 4- and 10-node tetrahedra are)");
        }
        if (type == 4 || type == 11) {
          const int order = type == 11 ? 2 : 1;
          if (tet_order != 0 && tet_order != order) in.fail("linear and quadratic tetrahedra cannot be mixed");
          tet_order = order;
        }
        const Index id = id_of_entity(dim, entity);
        for (std::int64_t k = 0; k < n; ++k) {
          in.expect_int("an element tag");
          std::array<Index, 10> ids{};
          for (int j = 0; j < nodes_per; ++j) {
            const std::int64_t tag = in.expect_int("a node tag");
            const auto it = node_index.find(tag);
            if (it == node_index.end())
              in.fail("element uses node " + std::to_string(tag) + ", which $Nodes does not define");
            ids[j] = it->second;
          }
          if (type == 1 && dim == 1) {
            line_segments[id].push_back({ids[0], ids[1]});
          } else if (type == 2 || type == 9) {
            mesh.boundary.push_back({ids[0], ids[1], ids[2]});
            mesh.boundary_patch.push_back(id);
            if (type == 9) mesh.boundary_edge_points.push_back({ids[3], ids[4], ids[5]});
          } else if (type == 4 || type == 11) {
            mesh.tets.push_back({ids[0], ids[1], ids[2], ids[3]});
            mesh.region.push_back(id);
            if (type == 11) {
              std::array<Index, 6> e;
              for (int j = 0; j < 6; ++j) e[GMSH_TET10_EDGES[j]] = ids[4 + j];
              mesh.edge_points.push_back(e);
            }
          }
        }
        seen += n;
      }
      if (seen != total)
        in.fail("$Elements declares " + std::to_string(total) + " elements but its blocks hold " +
                std::to_string(seen));
      expect_end(in, section);
    } else {
      skip_section(in, section);
    }
  }
  if (!have_format) throw Error(ErrorCode::FileFormat, path.string() + ": no $MeshFormat section");
  if (mesh.tets.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": contains no tetrahedra");
  if (mesh.quadratic() && mesh.boundary_edge_points.size() != mesh.boundary.size())
    throw Error(ErrorCode::FileFormat, path.string() + ": quadratic tetrahedra with 3-node boundary triangles");
  // Curves: polylines from consecutive segments (closed when the last ends at the first).
  for (const auto& [id, segs] : line_segments) {
    PolyLine line;
    const auto it = physical_names.find({1, id + 1});
    line.name = it != physical_names.end() ? it->second : "line_" + std::to_string(id);
    line.points.push_back(segs.front()[0]);
    for (std::size_t k = 0; k < segs.size(); ++k) {
      if (segs[k][0] != line.points.back())
        throw Error(ErrorCode::FileFormat,
                    path.string() + ": the line elements of curve " + line.name + " do not follow each other");
      line.points.push_back(segs[k][1]);
    }
    if (line.points.size() > 2 && line.points.back() == line.points.front()) {
      line.points.pop_back();
      line.closed = true;
    }
    mesh.lines.push_back(std::move(line));
  }
  // Region names: the groups that are some volume entity's first (the others, such as a
  // front's <line>_elements, are derived from the lines when writing).
  std::set<Index> region_tags;
  for (const auto& [entity, tag] : entity_physical)
    if (entity.dim == 3) region_tags.insert(tag);
  for (const auto& [key, name] : physical_names) {
    const auto [dim, tag] = key;
    if (dim == 2 && name != "patch_" + std::to_string(tag - 1)) mesh.patch_names[tag - 1] = name;
    if (dim == 3 && region_tags.count(tag) && name != "region_" + std::to_string(tag - 1))
      mesh.region_names[tag - 1] = name;
  }
  return mesh;
}

}  // namespace crackmesh::geometry
