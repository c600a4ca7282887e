// Isotropic remeshing of a patch-tagged triangulation with CGAL, one patch at a time in a
// mesh of its own. The edges between two patches are split first, to the finer of their
// two sizes, and never change after; each patch is then remeshed inside that border.
// (No OpenCASCADE here: its Handle macro and CGAL's do not mix.)
//
// Why a mesh per patch: CGAL's tangential relaxation computes the normal of every vertex
// of the mesh it is given, at a cost that grows with the cube of the vertex's valence. In
// one mesh of all patches, each patch's relaxation steps would pay again for every other
// patch, and for the fans that a split border leaves in the long BRepMesh facets of a
// patch not yet remeshed (hundreds of triangles around one point on a long cylinder).
#include "remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "crackmesh/geometry/error.h"

namespace crackmesh::surface {
namespace {

using geometry::Index;
using geometry::NO_INDEX;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

[[noreturn]] void not_manifold(std::size_t t) {
  throw geometry::Error(geometry::ErrorCode::MeshingFailed,
                        "the triangulation to remesh is not manifold at triangle " + std::to_string(t));
}

// Flips away triangles of no area (three points on a line: BRepMesh leaves some at the
// poles of spheres): each is flipped across its longest edge with the triangle on the
// other side, which splits that triangle at the flat one's middle point. When the two lie
// in different patches, that point joins their border and both new triangles take the
// other triangle's patch. A split border would make the flat ones polygons with all their
// points on one line, which no triangulation fills.
void flip_flat_triangles(geometry::SurfaceMesh& mesh) {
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
      link(t, true);
      link(u, true);
      ++flips;
    }
    if (flips == 0) return;
  }
}

}  // namespace

geometry::SurfaceMesh remesh_patches(const geometry::SurfaceMesh& input, double target,
                                     const std::map<Index, double>& patch_size) {
  geometry::SurfaceMesh in = input;
  flip_flat_triangles(in);
  auto size_of = [&](Index p) {
    const auto it = patch_size.find(p);
    return it != patch_size.end() ? it->second : target;
  };
  // The triangles on each edge, and each directed edge at most once (manifold, oriented).
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> edge_tris;
  {
    std::unordered_map<std::uint64_t, std::size_t> directed;
    for (std::size_t t = 0; t < in.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = in.triangles[t][k], b = in.triangles[t][(k + 1) % 3];
        if (!directed.emplace((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b), t).second)
          not_manifold(t);
        auto& list = edge_tris[edge_key(a, b)];
        list.push_back(t);
        if (list.size() > 2) not_manifold(t);
      }
  }
  // The border between patches, split evenly to the finer size of the patches on each
  // edge. The points made are the output's, after the input's.
  geometry::SurfaceMesh out;
  out.patch_names = in.patch_names;
  out.points = in.points;
  std::unordered_map<std::uint64_t, std::vector<Index>> border;  // from the smaller id to the larger, ends excluded
  for (std::size_t t = 0; t < in.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      Index a = in.triangles[t][k], b = in.triangles[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      const auto& tris = edge_tris.at(edge_key(a, b));
      if (tris.size() == 2 && in.patch[tris[0]] == in.patch[tris[1]]) continue;
      if (tris[0] != t) continue;  // once per edge
      double h = size_of(in.patch[tris[0]]);
      if (tris.size() == 2) h = std::min(h, size_of(in.patch[tris[1]]));
      const geometry::Vec3 pa = in.points[a], pb = in.points[b];
      const long pieces = std::max(1L, std::lround(geometry::distance(pa, pb) / h));
      auto& ids = border[edge_key(a, b)];
      for (long i = 1; i < pieces; ++i) {
        const double s = static_cast<double>(i) / static_cast<double>(pieces);
        ids.push_back(out.nb_points());
        out.points.push_back(pa + s * (pb - pa));
      }
    }

  std::map<Index, std::vector<std::size_t>> by_patch;
  for (std::size_t t = 0; t < in.triangles.size(); ++t) by_patch[in.patch[t]].push_back(t);
  for (const auto& [p, tris] : by_patch) {
    Mesh input;
    auto global = input.add_property_map<Mesh::Vertex_index, Index>("v:global", NO_INDEX).first;
    std::unordered_map<Index, Mesh::Vertex_index> local;
    auto vertex = [&](Index g) {
      const auto [it, made] = local.try_emplace(g);
      if (made) {
        const geometry::Vec3& q = out.points[g];
        it->second = input.add_vertex(Kernel::Point_3(q.x, q.y, q.z));
        global[it->second] = g;
      }
      return it->second;
    };
    std::vector<Mesh::Vertex_index> polygon;
    for (std::size_t t : tris) {
      polygon.clear();
      for (int k = 0; k < 3; ++k) {
        const Index a = in.triangles[t][k], b = in.triangles[t][(k + 1) % 3];
        polygon.push_back(vertex(a));
        const auto it = border.find(edge_key(a, b));
        if (it == border.end()) continue;
        if (a < b)
          for (Index g : it->second) polygon.push_back(vertex(g));
        else
          for (auto r = it->second.rbegin(); r != it->second.rend(); ++r) polygon.push_back(vertex(*r));
      }
      if (input.add_face(polygon) == Mesh::null_face()) not_manifold(t);
    }
    if (!PMP::triangulate_faces(input))
      throw geometry::Error(geometry::ErrorCode::MeshingFailed,
                            "could not triangulate the split border of patch " + std::to_string(p));
    // The patch's border (the mesh's) neither moves nor changes. Tangential relaxation
    // can fold a patch around a pole of its surface (a fan of many BRepMesh triangles):
    // a patch that crosses itself is remeshed again with fewer relaxation steps.
    Mesh mesh;
    for (int relaxation = 2; relaxation >= 0; --relaxation) {
      mesh = input;
      auto constrained = mesh.add_property_map<Mesh::Edge_index, bool>("e:constrained", false).first;
      auto fixed = mesh.add_property_map<Mesh::Vertex_index, bool>("v:fixed", false).first;
      for (Mesh::Edge_index e : mesh.edges())
        if (mesh.is_border(e)) {
          constrained[e] = true;
          fixed[mesh.vertex(e, 0)] = fixed[mesh.vertex(e, 1)] = true;
        }
      PMP::isotropic_remeshing(mesh.faces(), size_of(p), mesh,
                               CGAL::parameters::number_of_iterations(5)
                                   .edge_is_constrained_map(constrained)
                                   .vertex_is_constrained_map(fixed)
                                   .protect_constraints(true)
                                   .number_of_relaxation_steps(relaxation));
      if (relaxation == 0 || !PMP::does_self_intersect(mesh)) break;
    }
    // The border points keep their ids; the others may have moved (or reuse the slot of
    // a point removed) and are new points.
    global = mesh.property_map<Mesh::Vertex_index, Index>("v:global").first;
    for (Mesh::Vertex_index v : mesh.vertices())
      if (!mesh.is_border(v)) {
        const Kernel::Point_3& q = mesh.point(v);
        global[v] = out.nb_points();
        out.points.push_back({q.x(), q.y(), q.z()});
      }
    for (Mesh::Face_index f : mesh.faces()) {
      geometry::Triangle t;
      int k = 0;
      for (Mesh::Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f))) t[k++] = global[v];
      out.triangles.push_back(t);
      out.patch.push_back(p);
    }
  }
  // Drop the input points that remeshing removed, keeping the order of the others.
  std::vector<Index> renumber(out.points.size(), NO_INDEX);
  for (const auto& t : out.triangles)
    for (Index v : t) renumber[v] = 0;
  Index next = 0;
  for (std::size_t v = 0; v < renumber.size(); ++v)
    if (renumber[v] != NO_INDEX) {
      out.points[next] = out.points[v];
      renumber[v] = next++;
    }
  out.points.resize(next);
  for (auto& t : out.triangles)
    for (Index& v : t) v = renumber[v];
  return out;
}

}  // namespace crackmesh::surface
