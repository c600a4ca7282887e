// Planar CAD faces meshed in their plane with CGAL's constrained Delaunay refinement: what
// isotropic remeshing reaches in several rounds of splits, collapses, flips and relaxation,
// one refinement gives, several times faster, with the Delaunay angle bound. (See planar.h.)
#include "planar.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "crackmesh/geometry/stop.h"
#include "mesh_2d.h"

namespace crackmesh::surface {
namespace {

using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;
using mesh2d::CDT;
using mesh2d::Point2;

constexpr int SMOOTHING_ROUNDS = 2;

// The plane of a patch: an origin, two orthonormal directions in it, and the normal
// e1 x e2, which the patch's triangles face (counter-clockwise in (e1, e2) is outward).
struct Plane {
  Vec3 origin, e1, e2, normal;
  Point2 to2(const Vec3& p) const { return {geometry::dot(p - origin, e1), geometry::dot(p - origin, e2)}; }
  Vec3 to3(const Point2& q) const { return origin + q.x() * e1 + q.y() * e2; }
};

// The plane of the triangles `tris` when all their points lie in it (within 1e-8 of their
// extent); nullopt otherwise, or when they have no area.
std::optional<Plane> plane_of(const geometry::SurfaceMesh& mesh, const std::vector<Index>& tris) {
  Vec3 n{};
  geometry::Box3 box;
  for (Index t : tris) {
    const Triangle& f = mesh.triangles[t];
    const Vec3 &a = mesh.points[f[0]], &b = mesh.points[f[1]], &c = mesh.points[f[2]];
    n += geometry::cross(b - a, c - a);
    for (Index v : f) box.extend(mesh.points[v]);
  }
  const double length = geometry::norm(n);
  if (!(length > 0.0)) return std::nullopt;
  Plane plane;
  plane.normal = n / length;
  plane.origin = mesh.points[mesh.triangles[tris[0]][0]];
  const double tolerance = 1e-8 * geometry::norm(box.extent());
  for (Index t : tris)
    for (Index v : mesh.triangles[t])
      if (!(std::fabs(geometry::dot(mesh.points[v] - plane.origin, plane.normal)) <= tolerance)) return std::nullopt;
  plane.e1 = geometry::any_normal_to(plane.normal);
  plane.e2 = geometry::cross(plane.normal, plane.e1);
  return plane;
}

// The border edges of the triangles `tris`, as they run in them (a -> b, the patch on the
// left), sorted; nullopt when an edge runs twice the same way (not a manifold patch).
std::optional<std::vector<std::pair<Index, Index>>> border_of(const geometry::SurfaceMesh& mesh,
                                                              const std::vector<Index>& tris) {
  const auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  std::unordered_set<std::uint64_t> directed;
  directed.reserve(3 * tris.size());
  for (Index t : tris)
    for (int k = 0; k < 3; ++k)
      if (!directed.insert(key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])).second) return std::nullopt;
  std::vector<std::pair<Index, Index>> border;
  for (Index t : tris)
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (!directed.count(key(b, a))) border.push_back({a, b});
    }
  std::sort(border.begin(), border.end());
  return border;
}

// The border polygon(s) in a CDT, its points kept (never moved, their edges never split);
// nullopt when CGAL cannot take them as they are: two points at one place, edges that cross
// or pass through a point.
std::optional<CDT> border_triangulation(const geometry::SurfaceMesh& mesh, const Plane& plane,
                                        const std::vector<std::pair<Index, Index>>& border) {
  std::vector<Index> points;
  for (const auto& [a, b] : border) points.insert(points.end(), {a, b});
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  CDT cdt;
  std::map<Index, CDT::Vertex_handle> handle;
  try {
    for (Index v : points) {
      const CDT::Vertex_handle h = cdt.insert(plane.to2(mesh.points[v]));
      if (h->info().id != NO_INDEX) return std::nullopt;
      h->info().id = v;
      h->info().keep = true;
      handle[v] = h;
    }
    for (const auto& [a, b] : border) cdt.insert_constraint(handle[a], handle[b]);
  } catch (const std::exception&) {  // crossing constraints
    return std::nullopt;
  }
  if (cdt.number_of_vertices() != points.size()) return std::nullopt;
  for (const auto& [a, b] : border)
    if (!cdt.is_edge(handle[a], handle[b])) return std::nullopt;
  return cdt;
}

// The area of the faces in the domain of `cdt`.
double domain_area(const CDT& cdt) {
  double area = 0.0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) area += CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
  return area;
}

// 4 sqrt(3) area / (sum of squared edges): 1 for an equilateral triangle, 0 for a flat one,
// negative when it faces against `normal`.
double shape(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal) {
  const double area2 = geometry::dot(geometry::cross(b - a, c - a), normal);
  const double sum =
      geometry::squared_distance(a, b) + geometry::squared_distance(b, c) + geometry::squared_distance(c, a);
  return sum > 0.0 ? 2.0 * std::sqrt(3.0) * area2 / sum : 0.0;
}

// Lawson's flips in the plane: each edge between two of `tris` whose point across lies
// inside the circle through the other triangle's is flipped, sweep after sweep until none
// is (at most 6 sweeps). Border edges (one triangle in `tris`) stay.
void delaunay_flips(const geometry::SurfaceMesh& mesh, std::vector<Triangle>& tris, const Plane& plane) {
  const auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  std::unordered_map<std::uint64_t, Index> owner;  // directed edge a -> b: the triangle that runs it
  owner.reserve(3 * tris.size());
  const auto link = [&](Index t, bool add) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t e = key(tris[t][k], tris[t][(k + 1) % 3]);
      if (add)
        owner[e] = t;
      else
        owner.erase(e);
    }
  };
  for (Index t = 0; t < static_cast<Index>(tris.size()); ++t) link(t, true);
  const auto uv = [&](Index v) { return plane.to2(mesh.points[v]); };
  for (int sweep = 0; sweep < 6; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < static_cast<Index>(tris.size()); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = tris[t][k], b = tris[t][(k + 1) % 3], c = tris[t][(k + 2) % 3];
        const auto across = owner.find(key(b, a));
        if (across == owner.end()) continue;
        const Index u = across->second;
        Index d = NO_INDEX;
        for (Index x : tris[u])
          if (x != a && x != b) d = x;
        if (d == NO_INDEX || d == c) continue;
        const Point2 pa = uv(a), pb = uv(b), pc = uv(c), pd = uv(d);
        const double adx = pa.x() - pd.x(), ady = pa.y() - pd.y(), bdx = pb.x() - pd.x(), bdy = pb.y() - pd.y(),
                     cdx = pc.x() - pd.x(), cdy = pc.y() - pd.y();
        const double det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                           (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                           (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
        const double scale = CGAL::squared_distance(pa, pb);
        if (!(det > 1e-9 * scale * scale)) continue;  // (co-circular points stay: no flip-flop)
        // (a, b, c) and (b, a, d) become (c, a, d) and (d, b, c), both turning as before.
        if (!(CGAL::orientation(pc, pa, pd) == CGAL::LEFT_TURN && CGAL::orientation(pd, pb, pc) == CGAL::LEFT_TURN))
          continue;
        link(t, false);
        link(u, false);
        tris[t] = {c, a, d};
        tris[u] = {d, b, c};
        link(t, true);
        link(u, true);
        ++flips;
        break;
      }
    if (flips == 0) break;
  }
}

// One round of Laplacian smoothing of the points the refinement made (those from
// `first_new` on; the border's stay): each to the centroid of its neighbours, in the
// plane, when that raises the worst shape of its triangles.
void smooth_in_plane(geometry::SurfaceMesh& mesh, const std::vector<Triangle>& tris, Index first_new,
                     const Vec3& normal) {
  const Index n = mesh.nb_points() - first_new;
  if (n <= 0) return;
  // The triangles at each new point (compressed rows).
  std::vector<std::size_t> start(n + 1, 0);
  for (const Triangle& f : tris)
    for (Index v : f)
      if (v >= first_new) ++start[v - first_new + 1];
  for (Index i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<Index> at(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (Index t = 0; t < static_cast<Index>(tris.size()); ++t)
    for (Index v : tris[t])
      if (v >= first_new) at[fill[v - first_new]++] = t;
  auto& P = mesh.points;
  const auto worst = [&](Index i) {
    double q = HUGE_VAL;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const Triangle& f = tris[at[k]];
      q = std::min(q, shape(P[f[0]], P[f[1]], P[f[2]], normal));
    }
    return q;
  };
  for (Index i = 0; i < n; ++i) {
    const Index v = first_new + i;
    Vec3 centroid{};
    int count = 0;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k)
      for (Index w : tris[at[k]])
        if (w != v) centroid += P[w], ++count;  // each neighbour twice: the same centroid
    if (count == 0) continue;
    const Vec3 old = P[v];
    const double before = worst(i);
    P[v] = centroid / static_cast<double>(count);
    if (!(worst(i) > before)) P[v] = old;
  }
}

// One patch: its new triangles (and new points appended to `mesh`), or nullopt when it is
// left as it was.
std::optional<std::vector<Triangle>> mesh_planar_patch(geometry::SurfaceMesh& mesh, const std::vector<Index>& tris,
                                                       double longest) {
  // Step 1: the plane, the border and its triangulation.
  const std::optional<Plane> plane = plane_of(mesh, tris);
  if (!plane) return std::nullopt;
  const auto border = border_of(mesh, tris);
  if (!border || border->empty()) return std::nullopt;
  std::optional<CDT> cdt = border_triangulation(mesh, *plane, *border);
  if (!cdt) return std::nullopt;
  // Step 2: the domain, inside the border's outer loops and outside its holes; it must be
  // the patch (same area), else the border is not what the triangles bound.
  mesh2d::mark_domain_by_nesting(*cdt);
  double area = 0.0;
  for (Index t : tris) {
    const Triangle& f = mesh.triangles[t];
    const Vec3 &a = mesh.points[f[0]], &b = mesh.points[f[1]], &c = mesh.points[f[2]];
    area += 0.5 * geometry::dot(geometry::cross(b - a, c - a), plane->normal);
  }
  if (!(std::fabs(domain_area(*cdt) - area) <= 1e-6 * area)) return std::nullopt;
  // Step 3: refinement, border kept.
  mesh2d::refine_domain(*cdt, mesh2d::GradedCriteria(
                                  *cdt, [longest](const Point2&) { return longest; }, nullptr));
  // Step 4: the triangles, new points appended, then smoothed.
  const Index first_new = mesh.nb_points();
  std::vector<Triangle> out;
  for (auto f = cdt->finite_faces_begin(); f != cdt->finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      mesh2d::VertexInfo& info = f->vertex(k)->info();
      if (info.id == NO_INDEX) {
        info.id = mesh.nb_points();
        mesh.points.push_back(plane->to3(f->vertex(k)->point()));
      }
      t[k] = info.id;
    }
    out.push_back(t);
  }
  // Step 5: rounds of smoothing, each followed by flips to the Delaunay triangulation of the
  // points where they now are (the refinement's triangles had no angle below 20.7 degrees;
  // these come closer to equilateral).
  for (int round = 0; round < SMOOTHING_ROUNDS; ++round) {
    smooth_in_plane(mesh, out, first_new, plane->normal);
    delaunay_flips(mesh, out, *plane);
  }
  return out;
}

}  // namespace

std::set<Index> patches_of_at_least(const geometry::SurfaceMesh& mesh, const std::set<Index>& candidates,
                                    const std::function<double(Index)>& size_of, double min_triangles) {
  std::map<Index, double> area;
  for (Index t = 0; t < mesh.nb_triangles(); ++t) {
    if (!candidates.count(mesh.patch[t])) continue;
    const Triangle& f = mesh.triangles[t];
    area[mesh.patch[t]] += 0.5 * geometry::norm(geometry::cross(mesh.points[f[1]] - mesh.points[f[0]],
                                                                mesh.points[f[2]] - mesh.points[f[0]]));
  }
  std::set<Index> out;
  for (const auto& [patch, a] : area) {
    const double h = size_of(patch);
    if (a >= min_triangles * (std::sqrt(3.0) / 4.0) * h * h) out.insert(patch);
  }
  return out;
}

std::set<Index> mesh_planar_patches(geometry::SurfaceMesh& mesh, const std::set<Index>& planar,
                                    const std::function<double(Index)>& size_of, double longest) {
  std::map<Index, std::vector<Index>> tris_of;
  for (Index t = 0; t < mesh.nb_triangles(); ++t)
    if (planar.count(mesh.patch[t])) tris_of[mesh.patch[t]].push_back(t);
  std::set<Index> done;
  std::vector<char> dead(mesh.triangles.size(), 0);
  std::vector<std::pair<Index, Triangle>> made;
  for (const auto& [patch, tris] : tris_of) {
    geometry::check_stop();
    const auto triangles = mesh_planar_patch(mesh, tris, longest * size_of(patch));
    if (!triangles) continue;
    done.insert(patch);
    for (Index t : tris) dead[t] = 1;
    for (const Triangle& t : *triangles) made.push_back({patch, t});
  }
  if (done.empty()) return done;
  geometry::erase_triangles(mesh, dead);
  for (const auto& [patch, t] : made) {
    mesh.triangles.push_back(t);
    mesh.patch.push_back(patch);
  }
  return done;
}

}  // namespace crackmesh::surface
