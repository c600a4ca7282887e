// Isotropic remeshing of a patch-tagged triangulation with CGAL: edges between two
// patches stay on their polylines (constrained), points where three or more patches meet
// never move; an assembly is remeshed shell by shell with its borders kept. (No
// OpenCASCADE here: its Handle macro and CGAL's do not mix.)
#include "remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <tuple>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/stop.h"
#include "planar.h"

namespace crackmesh::surface {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
using geometry::edge_key;
using geometry::Index;
using geometry::NO_INDEX;

// A planar face's longest edge, in units of its size: no longer than the cleanup's
// refinement allows (4/3), the triangles' mean edge is then 0.91 of the size (isotropic
// remeshing: 0.92).
constexpr double PLANAR_LONGEST = 4.0 / 3.0;
// Only planar faces of this many triangles of their size or more are meshed in their
// plane: on smaller ones isotropic remeshing costs little, and its triangles are rounder
// (smallest angle 53 degrees on average after the cleanup, against 50), which the tets at
// a crack's mouth on a small face feel.
constexpr double PLANAR_MIN_TRIANGLES = 4000.0;

// Flips away triangles of no area (three points on a line: BRepMesh leaves some at the
// poles of spheres), which have no normal for CGAL's flips and relaxation to read and
// which bisection would only split into more: each is flipped across its longest edge with
// the triangle on the other side, which splits that triangle at the flat one's middle
// point. When the two lie in different patches, that point joins their border and both
// new triangles take the other triangle's patch. `owner` (if given) is a per-triangle
// tag that follows the patch.
void flip_flat_triangles(geometry::SurfaceMesh& mesh, std::vector<int>* owner = nullptr) {
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> edge_tris;
  auto link = [&](std::size_t t, bool add) {
    for (int k = 0; k < 3; ++k) {
      auto& list = edge_tris[edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])];
      if (add)
        list.push_back(t);
      else
        list.erase(std::find(list.begin(), list.end(), t));
    }
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) link(t, true);
  // Each flip splits the other triangle at the flat one's middle point: no new flat one
  // unless that triangle was flat too, which the next visit of it flips in turn.
  for (int pass = 0; pass < 4; ++pass) {
    int flips = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const geometry::Triangle f = mesh.triangles[t];
      const geometry::Vec3 &p0 = mesh.points[f[0]], &p1 = mesh.points[f[1]], &p2 = mesh.points[f[2]];
      int k = 0;  // the longest edge, from corner k to k + 1
      double longest = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double l = geometry::distance(mesh.points[f[i]], mesh.points[f[(i + 1) % 3]]);
        if (l > longest) longest = l, k = i;
      }
      if (!(geometry::norm(geometry::cross(p1 - p0, p2 - p0)) <= 1e-12 * longest * longest)) continue;
      const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      const auto& tris = edge_tris.at(edge_key(a, b));
      if (tris.size() != 2) continue;
      const std::size_t u = tris[0] == t ? tris[1] : tris[0];
      Index d = NO_INDEX;
      for (Index v : mesh.triangles[u])
        if (v != a && v != b) d = v;
      if (d == NO_INDEX || d == c || !edge_tris[edge_key(c, d)].empty()) continue;
      // (a, b, c) and (b, a, d) become (c, a, d) and (c, d, b): the same orientation.
      link(t, false);
      link(u, false);
      mesh.triangles[t] = {c, a, d};
      mesh.triangles[u] = {c, d, b};
      mesh.patch[t] = mesh.patch[u];
      if (owner) (*owner)[t] = (*owner)[u];
      link(t, true);
      link(u, true);
      ++flips;
    }
    if (flips == 0) return;
  }
}

// Splits every edge longer than `factor` times the size of its patches (the finer of two)
// at its midpoint, longest first, in both triangles on it. BRepMesh covers a cylinder with
// strips as long as the cylinder; CGAL's remeshing splits their long edges into fans of
// hundreds of triangles around the strips' ends, whose normals its tangential relaxation
// computes again for every patch, at a cost growing with the cube of their valence. Split
// longest first, each edge is the longest of both its triangles: no fans. With
// `borders`, only edges between patches for which borders(patch, patch) holds are split.
// `owner` (if given) is a per-triangle tag that the halves keep. Edges of more than two
// triangles (an assembly's) are split in all of them.
using BorderFilter = std::function<bool(Index, Index)>;
// How an edge is cut: in halves (each again while too long), or in equal pieces, as many
// as its limit asks (AtLimit) or, at least as many, of the size nearest its length (AtSize).
enum class Pieces { Halves, AtLimit, AtSize };
void bisect_long_edges(geometry::SurfaceMesh& mesh, const std::function<double(Index)>& size_of, double factor,
                       std::vector<int>* owner = nullptr, const BorderFilter& borders = {}, Pieces cut = Pieces::Halves) {
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> edge_tris;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) edge_tris[edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(t);
  auto limit = [&](const std::vector<std::size_t>& tris) {
    double h = HUGE_VAL;
    for (std::size_t t : tris) h = std::min(h, size_of(mesh.patch[t]));
    return factor * h;
  };
  // In equal pieces, an edge is split where a whole number of its pieces ends, and the two
  // parts cut into the rest.
  std::unordered_map<std::uint64_t, int> pieces;
  auto pieces_of = [&](Index a, Index b, double l, const std::vector<std::size_t>& tris) {
    const auto it = pieces.find(edge_key(a, b));
    if (it != pieces.end()) return it->second;
    const double most = limit(tris);
    const long at_limit = std::lround(std::ceil(l / most));
    return static_cast<int>(cut == Pieces::AtSize ? std::max(std::lround(l * factor / most), at_limit) : at_limit);
  };
  using Entry = std::tuple<double, Index, Index>;  // length, ends (the smaller first)
  std::priority_queue<Entry> heap;
  auto consider = [&](Index a, Index b) {
    if (a > b) std::swap(a, b);
    const auto it = edge_tris.find(edge_key(a, b));
    if (it == edge_tris.end()) return;
    if (borders) {
      const Index p = mesh.patch[it->second[0]];
      const auto other =
          std::find_if(it->second.begin(), it->second.end(), [&](std::size_t t) { return mesh.patch[t] != p; });
      if (other == it->second.end() || !borders(p, mesh.patch[*other])) return;
    }
    const double l = geometry::distance(mesh.points[a], mesh.points[b]);
    if (cut == Pieces::Halves ? l > limit(it->second) : pieces_of(a, b, l, it->second) > 1) heap.push({l, a, b});
  };
  // (The heap's order is total, so that the map's order does not matter.)
  for (const auto& [key, tris] : edge_tris)
    consider(static_cast<Index>(key >> 32), static_cast<Index>(key & 0xffffffffu));
  while (!heap.empty()) {
    const auto [l, a, b] = heap.top();
    heap.pop();
    const auto it = edge_tris.find(edge_key(a, b));
    if (it == edge_tris.end() || it->second.empty()) continue;
    const std::vector<std::size_t> tris = it->second;
    double at = 0.5;
    if (cut != Pieces::Halves) {
      const int n = pieces_of(a, b, l, tris);
      at = static_cast<double>(n / 2) / n;
      pieces[edge_key(a, static_cast<Index>(mesh.nb_points()))] = n / 2;
      pieces[edge_key(static_cast<Index>(mesh.nb_points()), b)] = n - n / 2;
    }
    edge_tris.erase(it);
    const Index m = mesh.nb_points();
    mesh.points.push_back((1.0 - at) * mesh.points[a] + at * mesh.points[b]);
    for (std::size_t t : tris) {
      const geometry::Triangle f = mesh.triangles[t];
      int k = 0;
      while (!((f[k] == a && f[(k + 1) % 3] == b) || (f[k] == b && f[(k + 1) % 3] == a))) ++k;
      const Index x = f[k], y = f[(k + 1) % 3], z = f[(k + 2) % 3];
      // (x, y, z) becomes (x, m, z) here and (m, y, z) at the end.
      const std::size_t u = mesh.triangles.size();
      mesh.triangles[t] = {x, m, z};
      mesh.triangles.push_back({m, y, z});
      mesh.patch.push_back(mesh.patch[t]);
      if (owner) owner->push_back((*owner)[t]);
      auto& yz = edge_tris[edge_key(y, z)];
      std::replace(yz.begin(), yz.end(), t, u);
      edge_tris[edge_key(x, m)].push_back(t);
      edge_tris[edge_key(m, y)].push_back(u);
      edge_tris[edge_key(m, z)].push_back(t);
      edge_tris[edge_key(m, z)].push_back(u);
    }
    for (std::size_t t : tris) {
      const geometry::Triangle& f = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) consider(f[k], f[(k + 1) % 3]);
    }
    for (std::size_t u = mesh.triangles.size() - tris.size(); u < mesh.triangles.size(); ++u) {
      const geometry::Triangle& f = mesh.triangles[u];
      for (int k = 0; k < 3; ++k) consider(f[k], f[(k + 1) % 3]);
    }
  }
}

// CGAL's isotropic remeshing of the closed manifold `in`, patch by patch, except the
// patches in `frozen` (kept as they are). With `protect`, no edge between two patches
// changes (they must be no longer than 4/3 of the finer size beside them). `source` (if
// given) receives for each point of the result the point of `in` it is, or NO_INDEX.
geometry::SurfaceMesh remesh_closed(const geometry::SurfaceMesh& in, double target,
                                    const std::map<geometry::Index, double>& patch_size, const std::set<Index>& frozen,
                                    bool protect, std::vector<Index>* source = nullptr) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex(in.points.size());
  for (std::size_t v = 0; v < in.points.size(); ++v)
    vertex[v] = mesh.add_vertex(Kernel::Point_3(in.points[v].x, in.points[v].y, in.points[v].z));
  auto patch = mesh.add_property_map<Mesh::Face_index, int>("f:patch", 0).first;
  auto from = mesh.add_property_map<Mesh::Vertex_index, Index>("v:source", NO_INDEX).first;
  for (std::size_t v = 0; v < in.points.size(); ++v) from[vertex[v]] = static_cast<Index>(v);
  for (std::size_t t = 0; t < in.triangles.size(); ++t) {
    const auto& f = in.triangles[t];
    const Mesh::Face_index fi = mesh.add_face(vertex[f[0]], vertex[f[1]], vertex[f[2]]);
    if (fi == Mesh::null_face())
      throw geometry::Error(geometry::ErrorCode::MeshingFailed,
                            "the triangulation to remesh is not manifold at triangle " + std::to_string(t));
    patch[fi] = in.patch[t];
  }
  // Constraints: edges between two CAD faces; fixed: points on three or more faces.
  auto constrained = mesh.add_property_map<Mesh::Edge_index, bool>("e:constrained", false).first;
  auto fixed = mesh.add_property_map<Mesh::Vertex_index, bool>("v:fixed", false).first;
  for (Mesh::Edge_index e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    constrained[e] = patch[mesh.face(h)] != patch[mesh.face(mesh.opposite(h))];
  }
  for (Mesh::Vertex_index v : mesh.vertices()) {
    std::set<int> around;
    for (Mesh::Face_index f : mesh.faces_around_target(mesh.halfedge(v))) around.insert(patch[f]);
    fixed[v] = around.size() >= 3;
  }
  // Remesh patch by patch, each to its own size (CGAL 5.5's target is uniform).
  std::map<int, std::vector<Mesh::Face_index>> by_patch;
  for (Mesh::Face_index f : mesh.faces()) by_patch[patch[f]].push_back(f);
  for (auto& [p, list] : by_patch) {
    geometry::check_stop();
    if (frozen.count(p)) continue;
    const auto it = patch_size.find(p);
    const double h = it != patch_size.end() ? it->second : target;
    // Faces made while remeshing other patches carry their patch in `patch`; gather again.
    std::vector<Mesh::Face_index> current;
    for (Mesh::Face_index f : mesh.faces())
      if (!mesh.is_removed(f) && patch[f] == p) current.push_back(f);
    PMP::isotropic_remeshing(current, h, mesh,
                             CGAL::parameters::number_of_iterations(5)
                                 .edge_is_constrained_map(constrained)
                                 .vertex_is_constrained_map(fixed)
                                 .face_patch_map(patch)
                                 .protect_constraints(protect)
                                 .collapse_constraints(false)
                                 .number_of_relaxation_steps(2));
  }
  mesh.collect_garbage();

  geometry::SurfaceMesh out;
  out.patch_names = in.patch_names;
  std::map<Mesh::Vertex_index, geometry::Index> id;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Kernel::Point_3& p = mesh.point(v);
    id[v] = out.nb_points();
    out.points.push_back({p.x(), p.y(), p.z()});
    if (source) source->push_back(from[v]);
  }
  for (Mesh::Face_index f : mesh.faces()) {
    geometry::Triangle t;
    int k = 0;
    for (Mesh::Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f))) t[k++] = id[v];
    out.triangles.push_back(t);
    out.patch.push_back(patch[f]);
  }
  return out;
}

// A patch's size: its entry in `patch_size`, else `target`.
std::function<double(Index)> size_of_patch(const std::map<Index, double>& patch_size, double target) {
  return [&patch_size, target](Index p) {
    const auto it = patch_size.find(p);
    return it != patch_size.end() ? it->second : target;
  };
}

}  // namespace

geometry::SurfaceMesh remesh_patches(const geometry::SurfaceMesh& input, double target,
                                     const std::map<geometry::Index, double>& patch_size,
                                     const std::set<Index>& planar, const std::map<Index, Cylinder>& cylinders) {
  geometry::SurfaceMesh in = input;
  const auto size_of = size_of_patch(patch_size, target);
  flip_flat_triangles(in);
  // The faces meshed in their plane or unrolled: large planar ones and cylinders.
  const std::set<Index> large = patches_of_at_least(in, planar, size_of, PLANAR_MIN_TRIANGLES);
  const auto frontal_border = [&](Index a, Index b) {
    return large.count(a) > 0 || large.count(b) > 0 || cylinders.count(a) > 0 || cylinders.count(b) > 0;
  };
  // Their borders cut in equal pieces (halves of halves would leave pieces anywhere between
  // 2/3 and 4/3 of the size, and their fronts would meet in poor triangles), the rest halved.
  bisect_long_edges(in, size_of, 4.0, nullptr, frontal_border, Pieces::AtLimit);
  bisect_long_edges(in, size_of, 4.0);
  std::set<Index> done;
  if (!large.empty() || !cylinders.empty()) {
    bisect_long_edges(in, size_of, 4.0 / 3.0, nullptr, frontal_border, Pieces::AtSize);
    done = mesh_planar_patches(in, large, size_of, PLANAR_LONGEST);
    for (Index p : mesh_cylinder_patches(in, cylinders, size_of)) done.insert(p);
    geometry::drop_unused_points(in);  // the planar faces' inner points
  }
  return remesh_closed(in, target, patch_size, done, false);
}

geometry::SurfaceMesh remesh_assembly(const geometry::SurfaceMesh& input, const std::vector<int>& input_owner,
                                      double target, const std::map<geometry::Index, double>& patch_size,
                                      const std::function<void(geometry::SurfaceMesh&)>& onto_geometry,
                                      const FinishShell& finish) {
  geometry::SurfaceMesh in = input;
  std::vector<int> owner = input_owner;
  const auto size_of = size_of_patch(patch_size, target);
  flip_flat_triangles(in, &owner);
  bisect_long_edges(in, size_of, 4.0, &owner);
  bisect_long_edges(in, size_of, 4.0 / 3.0, &owner, [](Index, Index) { return true; });
  onto_geometry(in);
  const int solids = owner.empty() ? 0 : *std::max_element(owner.begin(), owner.end()) + 1;
  std::map<Index, std::set<int>> owners_of_patch;
  for (std::size_t t = 0; t < in.triangles.size(); ++t) owners_of_patch[in.patch[t]].insert(owner[t]);

  // The joined result, its points with the solid that made them: a point the shells share
  // (on a border or a shared face) takes its place from the first, and later solids only
  // refer to it.
  geometry::SurfaceMesh out;
  out.patch_names = in.patch_names;
  std::vector<int> made_by;
  auto new_point = [&](const geometry::Vec3& p, int s) {
    out.points.push_back(p);
    made_by.push_back(s);
    return out.nb_points() - 1;
  };
  std::vector<Index> out_of_in(in.points.size(), NO_INDEX);
  std::set<Index> done;  // shared patches already in `out`
  for (int s = 0; s < solids; ++s) {
    // The solid's shell: its own triangles, and the shared faces that an earlier solid
    // remeshed, as they came out (reversed, frozen).
    geometry::SurfaceMesh shell;
    shell.patch_names = in.patch_names;
    std::vector<Index> global;  // shell point -> point of `out`
    std::unordered_map<Index, Index> local;
    auto shell_point = [&](Index g) {
      const auto [it, added] = local.try_emplace(g, shell.nb_points());
      if (added) {
        shell.points.push_back(out.points[g]);
        global.push_back(g);
      }
      return it->second;
    };
    std::set<Index> frozen;
    for (std::size_t t = 0; t < in.triangles.size(); ++t) {
      if (owner[t] != s) continue;
      if (done.count(in.patch[t])) {
        frozen.insert(in.patch[t]);
        continue;
      }
      geometry::Triangle f;
      for (int k = 0; k < 3; ++k) {
        Index& g = out_of_in[in.triangles[t][k]];
        if (g == NO_INDEX) g = new_point(in.points[in.triangles[t][k]], s);
        f[k] = shell_point(g);
      }
      shell.triangles.push_back(f);
      shell.patch.push_back(in.patch[t]);
    }
    const std::size_t earlier = out.triangles.size();
    for (std::size_t t = 0; t < earlier; ++t)
      if (frozen.count(out.patch[t])) {
        const geometry::Triangle& f = out.triangles[t];
        shell.triangles.push_back({shell_point(f[0]), shell_point(f[2]), shell_point(f[1])});
        shell.patch.push_back(out.patch[t]);
      }
    std::vector<Index> source;
    geometry::SurfaceMesh remeshed = remesh_closed(shell, target, patch_size, frozen, true, &source);
    std::vector<Index> id(remeshed.points.size());
    for (std::size_t v = 0; v < remeshed.points.size(); ++v)
      id[v] = source[v] != NO_INDEX ? global[source[v]] : new_point(remeshed.points[v], s);
    finish(remeshed, frozen);
    for (std::size_t v = 0; v < remeshed.points.size(); ++v) {
      if (v >= id.size())
        id.push_back(new_point(remeshed.points[v], s));
      else if (made_by[id[v]] == s)
        out.points[id[v]] = remeshed.points[v];
    }
    for (std::size_t t = 0; t < remeshed.triangles.size(); ++t) {
      const geometry::Triangle& f = remeshed.triangles[t];
      out.triangles.push_back({id[f[0]], id[f[1]], id[f[2]]});
      out.patch.push_back(remeshed.patch[t]);
    }
    for (const auto& [patch, of] : owners_of_patch)
      if (of.count(s) && of.size() > 1) done.insert(patch);
  }
  geometry::drop_unused_points(out);  // those remeshing and the cleanup removed
  return out;
}

}  // namespace crackmesh::surface
