// Abaqus / CalculiX input deck (.inp): *NODE, *ELEMENT TYPE=C3D4 (C3D10 for a quadratic
// mesh, edge nodes 5..10 on edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4) with an ELSET per
// region, an NSET per region and per patch, a *SURFACE TYPE=ELEMENT per patch, and an
// ordered NSET per polyline (crack front), marked "** crackmesh line closed|open", with an
// ELSET <line>_elements of the elements touching it
// (element, face label). Comment lines "** crackmesh region <id>" and
// "** crackmesh patch <id>" before a set carry the ids back to the reader.
//
// C3D4 face labels (node lists as Abaqus gives them, normals inward):
//   S1 = (1, 2, 3)  S2 = (1, 4, 2)  S3 = (2, 4, 3)  S4 = (3, 4, 1)
// i.e. S1 is our face 3 (opposite d), S2 face 2, S3 face 0 and S4 face 1.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

constexpr int FACE_OF_LABEL[4] = {3, 2, 0, 1};  // S1..S4 -> local face (opposite vertex)
constexpr int LABEL_OF_FACE[4] = {3, 4, 2, 1};  // local face -> S label

struct FaceKey {
  Index a, b, c;
  bool operator==(const FaceKey&) const = default;
};
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    return (static_cast<std::size_t>(k.a) * 73856093u) ^ (static_cast<std::size_t>(k.b) * 19349663u) ^
           (static_cast<std::size_t>(k.c) * 83492791u);
  }
};
FaceKey sorted_key(Index a, Index b, Index c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// A label valid in Abaqus: letters, digits and underscores, starting with a letter.
std::string set_name(const std::map<Index, std::string>& names, Index id, const char* prefix) {
  std::string s = patch_name(names, id, prefix);
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') ch = '_';
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = std::string(prefix) + "_" + s;
  return s.substr(0, 80);
}

// A coordinate as CalculiX reads it: at most 20 characters a field. The shortest exact
// form when it fits (almost always), else as many digits as fit (tiny values near zero
// with a sign and an exponent).
std::string inp_number(double v) {
  char tmp[40];
  const auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
  std::string s(tmp, res.ptr);
  for (int digits = 14; s.size() > 20 && digits > 0; --digits) {
    std::snprintf(tmp, sizeof tmp, "%.*e", digits, v);
    s = tmp;
  }
  return s;
}

void write_id_list(io_detail::FileWriter& out, const std::vector<Index>& ids) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    out << ids[k] + 1;
    out << ((k + 1) % 16 == 0 || k + 1 == ids.size() ? "\n" : ", ");
  }
}

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& ch : r) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return r;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (!out.empty() && out.back().empty()) out.pop_back();  // trailing comma
  return out;
}

}  // namespace

void write_inp(const TetMesh& mesh, const std::filesystem::path& path) {
  if (mesh.tets.empty()) throw Error(ErrorCode::InvalidMesh, path.string() + ": the mesh has no tetrahedra");
  // Locate each boundary triangle as an outward face of a tet: a face triple is shared
  // by at most two tets (more means the mesh is not manifold, and no match is taken).
  struct FaceUse {
    std::pair<Index, int> use[2];
    int count = 0;
  };
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> faces;
  faces.reserve(mesh.tets.size() * 3);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& k = mesh.tets[t];
    for (int f = 0; f < 4; ++f) {
      const auto& lf = TET_FACES[f];
      FaceUse& u = faces[sorted_key(k[lf[0]], k[lf[1]], k[lf[2]])];
      if (u.count < 2) u.use[u.count] = {static_cast<Index>(t), f};
      ++u.count;
    }
  }
  std::map<Index, std::vector<std::pair<Index, int>>> patch_faces;
  std::map<Index, std::vector<Index>> patch_nodes, region_nodes;
  for (std::size_t b = 0; b < mesh.boundary.size(); ++b) {
    const Triangle& tri = mesh.boundary[b];
    const auto it = faces.find(sorted_key(tri[0], tri[1], tri[2]));
    bool found = false;
    if (it != faces.end() && it->second.count <= 2) {
      for (int j = 0; j < it->second.count && !found; ++j) {
        const auto [t, f] = it->second.use[j];
        const Tet& k = mesh.tets[t];
        const auto& lf = TET_FACES[f];
        for (int r = 0; r < 3 && !found; ++r)
          if (k[lf[r]] == tri[0] && k[lf[(r + 1) % 3]] == tri[1] && k[lf[(r + 2) % 3]] == tri[2]) {
            patch_faces[mesh.boundary_patch[b]].push_back({t, f});
            found = true;
          }
      }
    }
    if (!found)
      throw Error(ErrorCode::InvalidMesh,
                  path.string() + ": boundary triangle " + std::to_string(b) + " is not an outward face of any tet");
    for (Index v : tri) patch_nodes[mesh.boundary_patch[b]].push_back(v);
  }
  const bool quadratic = mesh.quadratic();
  if (quadratic &&
      (mesh.edge_points.size() != mesh.tets.size() || mesh.boundary_edge_points.size() != mesh.boundary.size()))
    throw Error(ErrorCode::InvalidMesh,
                path.string() + ": a quadratic mesh needs edge points for every tet and triangle");
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    for (Index v : mesh.tets[t]) region_nodes[mesh.region[t]].push_back(v);
    if (quadratic)
      for (Index v : mesh.edge_points[t]) region_nodes[mesh.region[t]].push_back(v);
  }
  if (quadratic)
    for (std::size_t b = 0; b < mesh.boundary.size(); ++b)
      for (Index v : mesh.boundary_edge_points[b]) patch_nodes[mesh.boundary_patch[b]].push_back(v);
  auto unique_sorted = [](std::vector<Index>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };

  io_detail::FileWriter out(path);
  const char* type = quadratic ? "C3D10" : "C3D4";
  out << "** crackmesh volume mesh: " << mesh.points.size() << " nodes, " << mesh.tets.size() << ' ' << type
      << " elements\n";
  out << "*HEADING\ncrackmesh mesh\n*NODE, NSET=NALL\n";
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const Vec3& p = mesh.points[v];
    out << static_cast<std::int64_t>(v + 1) << ", " << inp_number(p.x) << ", " << inp_number(p.y) << ", "
        << inp_number(p.z) << '\n';
  }
  // One block per region (element ids are the tets' positions, in any order within it).
  std::map<Index, std::vector<std::size_t>> region_tets;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) region_tets[mesh.region[t]].push_back(t);
  for (const auto& [r, list] : region_tets) {
    out << "** crackmesh region " << r << '\n';
    out << "*ELEMENT, TYPE=" << type << ", ELSET=" << set_name(mesh.region_names, r, "region") << '\n';
    for (const std::size_t t : list) {
      const Tet& k = mesh.tets[t];
      out << static_cast<std::int64_t>(t + 1) << ", " << k[0] + 1 << ", " << k[1] + 1 << ", " << k[2] + 1 << ", "
          << k[3] + 1;
      if (quadratic)
        for (int e : TET10_EDGE_ORDER) out << ", " << mesh.edge_points[t][e] + 1;
      out << '\n';
    }
  }
  for (auto& [r, nodes] : region_nodes) {
    unique_sorted(nodes);
    out << "** crackmesh region " << r << '\n';
    out << "*NSET, NSET=" << set_name(mesh.region_names, r, "region") << '\n';
    write_id_list(out, nodes);
  }
  for (auto& [p, list] : patch_faces) {
    std::vector<Index>& nodes = patch_nodes[p];
    unique_sorted(nodes);
    const std::string name = set_name(mesh.patch_names, p, "patch");
    out << "** crackmesh patch " << p << '\n';
    out << "*NSET, NSET=" << name << '\n';
    write_id_list(out, nodes);
    out << "** crackmesh patch " << p << '\n';
    out << "*SURFACE, NAME=" << name << ", TYPE=ELEMENT\n";
    for (const auto& [t, f] : list) out << t + 1 << ", S" << LABEL_OF_FACE[f] << '\n';
  }
  for (const PolyLine& line : mesh.lines) {
    out << "** crackmesh line " << (line.closed ? "closed" : "open") << '\n';
    out << "*NSET, NSET=" << line.name << '\n';
    write_id_list(out, line.points);
    // The elements touching the line (a crack front's ring of elements).
    std::vector<char> on_line(mesh.points.size(), 0);
    for (Index v : line.points) on_line[v] = 1;
    std::vector<Index> touching;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const Tet& k = mesh.tets[t];
      if (on_line[k[0]] || on_line[k[1]] || on_line[k[2]] || on_line[k[3]]) touching.push_back(static_cast<Index>(t));
    }
    if (!touching.empty()) {
      out << "*ELSET, ELSET=" << line.name << "_elements\n";
      write_id_list(out, touching);
    }
  }
  out.commit();
}

TetMesh read_inp(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string data = io_detail::read_file(path);
  if (data.empty()) throw Error(ErrorCode::FileFormat, p + ": empty file");
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::FileFormat, p + ":" + std::to_string(line_no) + ": " + what);
  };
  auto parse_int = [&](std::string_view s, const char* what) {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
      fail(std::string("expected an integer for ") + what + ", got " + io_detail::quoted(s));
    return v;
  };
  auto parse_double = [&](std::string_view s, const char* what) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
      fail(std::string("expected a number for ") + what + ", got " + io_detail::quoted(s));
    if (!std::isfinite(v)) fail(std::string(what) + " is not a finite number");
    return v;
  };

  enum class Block { None, Node, Element, Surface, Elset, Line, Skip };
  int pending_line = -1;  // "** crackmesh line closed|open" before its *NSET: 1 closed, 0 open, -1 none
  Block block = Block::None;
  std::vector<std::pair<std::int64_t, Vec3>> nodes;
  struct RawTet {
    std::int64_t id;
    std::array<std::int64_t, 10> nodes;
    Index region;
    int line;
  };
  std::vector<RawTet> tets;
  int element_nodes = 0;  // 4 or 10, from the first *ELEMENT
  struct RawFace {
    std::string element;  // element id or elset name
    int label;
    Index patch;
    int line;
  };
  std::vector<RawFace> surface_faces;
  std::vector<PolyLine> mesh_lines;
  std::vector<std::vector<std::pair<std::int64_t, int>>> line_nodes;  // (node id, line number) per line
  std::map<std::string, std::vector<std::int64_t>> elsets;
  std::string current_elset;
  io_detail::LabelIds region_ids("region"), patch_ids("patch");
  std::map<Index, std::string> region_names, patch_names;
  std::optional<Index> pending_region, pending_patch;
  Index current_region = 0, current_patch = 0;
  bool elset_generate = false;

  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    const std::string_view line = trim(std::string_view(data).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    if (line.substr(0, 2) == "**") {
      const std::string_view c = trim(line.substr(2));
      if (c.substr(0, 15) == "crackmesh line ") pending_line = trim(c.substr(15)) == "closed" ? 1 : 0;
      for (const auto& [prefix, slot] : {std::pair{std::string_view("crackmesh region "), &pending_region},
                                         std::pair{std::string_view("crackmesh patch "), &pending_patch}}) {
        if (c.substr(0, prefix.size()) == prefix)
          *slot = static_cast<Index>(parse_int(trim(c.substr(prefix.size())), "the id"));
      }
      continue;
    }
    if (line.front() == '*') {
      const auto parts = split_commas(line.substr(1));
      const std::string keyword = upper(parts.empty() ? "" : parts[0]);
      std::map<std::string, std::string> options;
      for (std::size_t k = 1; k < parts.size(); ++k) {
        const std::size_t eq = parts[k].find('=');
        options[upper(trim(parts[k].substr(0, eq)))] =
            eq == std::string_view::npos ? "" : std::string(trim(parts[k].substr(eq + 1)));
      }
      block = Block::Skip;
      if (keyword == "NODE") {
        block = Block::Node;
      } else if (keyword == "ELEMENT") {
        const std::string type = upper(options["TYPE"]);
        if (type != "C3D4" && type != "C3D10") {
          throw Error(ErrorCode::UnsupportedFormat, p + ":" + std::to_string(line_no) + ": element type " +
                                                        io_detail::quoted(type) +
                                                        " is not supported (only C3D4 and C3D10)");
        }
        const int nodes_per = type == "C3D10" ? 10 : 4;
        if (element_nodes != 0 && element_nodes != nodes_per)
          fail("C3D4 and C3D10 elements cannot be mixed in one mesh");
        element_nodes = nodes_per;
        block = Block::Element;
        current_elset = options["ELSET"];
        current_region = pending_region ? *pending_region : region_ids.id_of(current_elset, region_names);
        if (pending_region && !current_elset.empty() && current_elset != "region_" + std::to_string(*pending_region))
          region_names[*pending_region] = current_elset;
      } else if (keyword == "ELSET") {
        block = Block::Elset;
        current_elset = options["ELSET"];
        elset_generate = options.count("GENERATE") > 0;
      } else if (keyword == "SURFACE") {
        const std::string type = upper(options.count("TYPE") ? options["TYPE"] : "ELEMENT");
        if (type == "ELEMENT") {
          block = Block::Surface;
          const std::string name = options["NAME"];
          current_patch = pending_patch ? *pending_patch : patch_ids.id_of(name, patch_names);
          if (pending_patch && !name.empty() && name != "patch_" + std::to_string(*pending_patch))
            patch_names[*pending_patch] = name;
        }
      }
      if (keyword == "NSET" && pending_line >= 0) {
        block = Block::Line;
        mesh_lines.push_back({options["NSET"], {}, pending_line == 1});
        line_nodes.emplace_back();
      }
      pending_line = -1;
      pending_region.reset();
      if (keyword != "NSET") pending_patch.reset();
      continue;
    }
    const auto fields = split_commas(line);
    switch (block) {
      case Block::Node: {
        if (fields.size() < 4) fail("a node line needs an id and three coordinates");
        nodes.push_back({parse_int(fields[0], "the node id"),
                         {parse_double(fields[1], "x"), parse_double(fields[2], "y"), parse_double(fields[3], "z")}});
        break;
      }
      case Block::Element: {
        if (static_cast<int>(fields.size()) != element_nodes + 1)
          fail(element_nodes == 4 ? "a C3D4 line needs an element id and four node ids"
                                  : "a C3D10 line needs an element id and ten node ids");
        RawTet t{parse_int(fields[0], "the element id"), {}, current_region, line_no};
        for (int k = 0; k < element_nodes; ++k) t.nodes[k] = parse_int(fields[1 + k], "a node id");
        tets.push_back(t);
        if (!current_elset.empty()) elsets[upper(current_elset)].push_back(t.id);
        break;
      }
      case Block::Elset: {
        auto& list = elsets[upper(current_elset)];
        if (elset_generate) {
          if (fields.size() < 2) fail("an ELSET GENERATE line needs first, last[, step]");
          const std::int64_t a = parse_int(fields[0], "the first id"), b = parse_int(fields[1], "the last id");
          const std::int64_t step = fields.size() > 2 ? parse_int(fields[2], "the step") : 1;
          if (step <= 0) fail("the step must be positive");
          for (std::int64_t v = a; v <= b; v += step) list.push_back(v);
        } else {
          for (const auto& f : fields) list.push_back(parse_int(f, "an element id"));
        }
        break;
      }
      case Block::Surface: {
        if (fields.size() != 2) fail("a surface line needs an element (or element set) and a face label");
        const std::string label = upper(fields[1]);
        if (label.size() != 2 || label[0] != 'S' || label[1] < '1' || label[1] > '4')
          fail("face label " + io_detail::quoted(fields[1]) + " is not one of S1 to S4");
        surface_faces.push_back({std::string(fields[0]), label[1] - '1', current_patch, line_no});
        break;
      }
      case Block::Line: {
        for (std::string_view f : fields)
          if (!f.empty()) line_nodes.back().push_back({parse_int(f, "a node id"), line_no});
        break;
      }
      case Block::None:
        fail("data line before any keyword");
      case Block::Skip:
        break;
    }
  }

  TetMesh mesh;
  std::stable_sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::unordered_map<std::int64_t, Index> node_index;
  for (const auto& [id, pt] : nodes) {
    if (!node_index.emplace(id, mesh.nb_points()).second)
      throw Error(ErrorCode::FileFormat, p + ": node " + std::to_string(id) + " is defined twice");
    mesh.points.push_back(pt);
  }
  // Tets in the order of their ids (the writer groups them by region).
  std::stable_sort(tets.begin(), tets.end(), [](const RawTet& a, const RawTet& b) { return a.id < b.id; });
  std::unordered_map<std::int64_t, Index> tet_index;
  for (const RawTet& t : tets) {
    Index k10[10];
    for (int j = 0; j < element_nodes; ++j) {
      const auto it = node_index.find(t.nodes[j]);
      if (it == node_index.end()) {
        line_no = t.line;
        fail("element " + std::to_string(t.id) + " uses node " + std::to_string(t.nodes[j]) + ", which is not defined");
      }
      k10[j] = it->second;
    }
    const Tet k{k10[0], k10[1], k10[2], k10[3]};
    if (element_nodes == 10) {
      std::array<Index, 6> e;
      for (int j = 0; j < 6; ++j) e[TET10_EDGE_ORDER[j]] = k10[4 + j];
      mesh.edge_points.push_back(e);
    }
    if (!tet_index.emplace(t.id, mesh.nb_tets()).second) {
      line_no = t.line;
      fail("element " + std::to_string(t.id) + " is defined twice");
    }
    mesh.tets.push_back(k);
    mesh.region.push_back(t.region);
  }
  if (mesh.tets.empty()) throw Error(ErrorCode::FileFormat, p + ": contains no C3D4 or C3D10 elements");
  for (const RawFace& f : surface_faces) {
    line_no = f.line;
    std::vector<std::int64_t> ids;
    std::int64_t id = 0;
    const auto [ptr, ec] = std::from_chars(f.element.data(), f.element.data() + f.element.size(), id);
    if (ec == std::errc() && ptr == f.element.data() + f.element.size()) {
      ids.push_back(id);
    } else {
      const auto it = elsets.find(upper(f.element));
      if (it == elsets.end()) fail("element set " + io_detail::quoted(f.element) + " is not defined");
      ids = it->second;
    }
    for (std::int64_t e : ids) {
      const auto it = tet_index.find(e);
      if (it == tet_index.end()) fail("surface face on element " + std::to_string(e) + ", which is not a tet element");
      const Tet& k = mesh.tets[it->second];
      const auto& lf = TET_FACES[FACE_OF_LABEL[f.label]];
      mesh.boundary.push_back({k[lf[0]], k[lf[1]], k[lf[2]]});
      mesh.boundary_patch.push_back(f.patch);
      if (mesh.quadratic()) {
        std::array<Index, 3> mids;
        for (int i = 0; i < 3; ++i) {
          const int a = lf[i], b = lf[(i + 1) % 3];
          for (int e = 0; e < 6; ++e)
            if ((TET_EDGES[e][0] == a && TET_EDGES[e][1] == b) || (TET_EDGES[e][0] == b && TET_EDGES[e][1] == a))
              mids[i] = mesh.edge_points[it->second][e];
        }
        mesh.boundary_edge_points.push_back(mids);
      }
    }
  }
  for (std::size_t l = 0; l < mesh_lines.size(); ++l) {
    for (const auto& [node, at] : line_nodes[l]) {
      const auto it = node_index.find(node);
      if (it == node_index.end()) {
        line_no = at;
        fail("line " + mesh_lines[l].name + " uses node " + std::to_string(node) + ", which is not defined");
      }
      mesh_lines[l].points.push_back(it->second);
    }
  }
  mesh.lines = std::move(mesh_lines);
  mesh.region_names = std::move(region_names);
  mesh.patch_names = std::move(patch_names);
  return mesh;
}

}  // namespace crackmesh::geometry
