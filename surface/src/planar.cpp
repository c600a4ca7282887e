// Planar and cylindrical CAD faces meshed in their plane or unrolled, by frontal-Delaunay
// insertion in a constrained Delaunay triangulation of their border (frontal_2d.h): rows of
// near-equilateral triangles (a mean smallest angle of 56-57 degrees on a box's and a CT
// specimen's faces, 49.6 with CGAL's Delaunay refinement; 56 on a cylinder's side, some 47
// with CGAL's isotropic remeshing). (See planar.h.)
#include "planar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "crackmesh/geometry/stop.h"
#include "frontal_2d.h"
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
// Frontal insertion accepts a triangle whose circumradius is within this of an equilateral
// one's at the size: its longest edge is then at most 1.15 x 2 / sqrt(3) = 4/3 of the size
// (the cleanup's refinement bound).
constexpr double FRONTAL_ACCEPT = 1.15;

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
template <class Chart>
std::optional<CDT> border_triangulation(const geometry::SurfaceMesh& mesh, const Chart& chart,
                                        const std::vector<std::pair<Index, Index>>& border) {
  std::vector<Index> points;
  for (const auto& [a, b] : border) points.insert(points.end(), {a, b});
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  CDT cdt;
  std::map<Index, CDT::Vertex_handle> handle;
  try {
    for (Index v : points) {
      const CDT::Vertex_handle h = cdt.insert(chart.to2(mesh.points[v]));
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

// The triangles of `cdt`'s domain, by the patch's point ids: a vertex without one (a point
// the refinement made) gets the next id, `chart.to3` of it appended to `mesh`.
template <class Chart>
std::vector<Triangle> domain_triangles(CDT& cdt, geometry::SurfaceMesh& mesh, const Chart& chart) {
  std::vector<Triangle> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      mesh2d::VertexInfo& info = f->vertex(k)->info();
      if (info.id == NO_INDEX) {
        info.id = mesh.nb_points();
        mesh.points.push_back(chart.to3(f->vertex(k)->point()));
      }
      t[k] = info.id;
    }
    out.push_back(t);
  }
  return out;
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
  // Step 3: frontal insertion, border kept.
  const double size = 0.75 * longest;  // (frontal insertion keeps edges within 4/3 of it)
  mesh2d::frontal_refine(*cdt, [size](const Point2&) { return size; }, FRONTAL_ACCEPT);
  // Step 4: the triangles, new points appended, then smoothed.
  const Index first_new = mesh.nb_points();
  std::vector<Triangle> out = domain_triangles(*cdt, mesh, *plane);
  // Step 5: rounds of smoothing, each followed by flips to the Delaunay triangulation of the
  // points where they now are (the refinement's triangles had no angle below 20.7 degrees;
  // these come closer to equilateral).
  for (int round = 0; round < SMOOTHING_ROUNDS; ++round) {
    smooth_in_plane(mesh, out, first_new, plane->normal);
    delaunay_flips(mesh, out, *plane);
  }
  return out;
}

// A cylinder unrolled: x = radius times the angle about the axis from `reference` (the
// middle of the patch's angles), y = the height along the axis; `mirror` flips x so that the
// patch's triangles turn counter-clockwise.
struct CylinderChart {
  Vec3 origin, axis, e1, e2;
  double radius = 0.0, reference = 0.0;
  bool mirror = false;
  double angle(const Vec3& p) const {
    const Vec3 d = p - origin;
    return std::atan2(geometry::dot(d, e2), geometry::dot(d, e1));
  }
  Point2 to2(const Vec3& p) const {
    double a = angle(p) - reference;
    a = std::remainder(a, 2.0 * M_PI);
    const double x = radius * a;
    return {mirror ? -x : x, geometry::dot(p - origin, axis)};
  }
  Vec3 to3(const Point2& q) const {
    const double a = (mirror ? -q.x() : q.x()) / radius + reference;
    return origin + q.y() * axis + radius * (std::cos(a) * e1 + std::sin(a) * e2);
  }
};

// The chart of `cyl` (reference angle 0, not mirrored), or nullopt when a point of the
// triangles `tris` is off the cylinder.
std::optional<CylinderChart> cylinder_frame(const geometry::SurfaceMesh& mesh, const std::vector<Index>& tris,
                                            const Cylinder& cyl) {
  if (!(cyl.radius > 0.0) || !(geometry::norm(cyl.axis) > 0.0)) return std::nullopt;
  CylinderChart chart;
  chart.origin = cyl.origin;
  chart.axis = cyl.axis / geometry::norm(cyl.axis);
  chart.radius = cyl.radius;
  chart.e1 = geometry::any_normal_to(chart.axis);
  chart.e2 = geometry::cross(chart.axis, chart.e1);
  for (Index t : tris)
    for (Index v : mesh.triangles[t]) {
      const Vec3 d = mesh.points[v] - chart.origin;
      const double r = geometry::norm(d - geometry::dot(d, chart.axis) * chart.axis);
      if (!(std::fabs(r - cyl.radius) <= 0.05 * cyl.radius)) return std::nullopt;
    }
  return chart;
}

// The signed area of the triangles unrolled by `chart`, each about its first point (a
// triangle across the chart's cut is unrolled whole); nullopt when one spans more than 90
// degrees.
std::optional<double> unrolled_area(const geometry::SurfaceMesh& mesh, const std::vector<Index>& tris,
                                    const CylinderChart& chart) {
  const double period = 2.0 * M_PI * chart.radius;
  double area = 0.0;
  for (Index t : tris) {
    const Triangle& f = mesh.triangles[t];
    Point2 q[3];
    for (int k = 0; k < 3; ++k) {
      q[k] = chart.to2(mesh.points[f[k]]);
      if (k > 0) q[k] = Point2(q[0].x() + std::remainder(q[k].x() - q[0].x(), period), q[k].y());
    }
    const double span = std::max({q[0].x(), q[1].x(), q[2].x()}) - std::min({q[0].x(), q[1].x(), q[2].x()});
    if (span > 0.25 * period) return std::nullopt;
    area += CGAL::area(q[0], q[1], q[2]);
  }
  return area;
}

// The points' angles leave a gap of 30 degrees or more: the patch does not wrap around its
// axis, and its chart's reference is opposite the gap's middle.
std::optional<double> reference_off_gap(const geometry::SurfaceMesh& mesh, const std::vector<Index>& tris,
                                        const CylinderChart& chart) {
  std::vector<double> angles;
  for (Index t : tris)
    for (Index v : mesh.triangles[t]) angles.push_back(chart.angle(mesh.points[v]));
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2.0 * M_PI - angles.back(), after = angles.back();
  for (std::size_t i = 1; i < angles.size(); ++i)
    if (angles[i] - angles[i - 1] > gap) gap = angles[i] - angles[i - 1], after = angles[i - 1];
  if (gap < M_PI / 6.0) return std::nullopt;
  return after + 0.5 * gap + M_PI;
}

// The border's loops (each closed: from a point back to it along `border`'s directed
// edges); nullopt when a point starts two border edges.
std::optional<std::vector<std::vector<Index>>> border_loops(const std::vector<std::pair<Index, Index>>& border) {
  std::map<Index, Index> next;
  for (const auto& [a, b] : border)
    if (!next.emplace(a, b).second) return std::nullopt;
  std::vector<std::vector<Index>> loops;
  std::set<Index> seen;
  for (const auto& [a, b] : border) {
    if (seen.count(a)) continue;
    std::vector<Index> loop;
    for (Index v = a; !seen.count(v);) {
      seen.insert(v);
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) return std::nullopt;
      v = it->second;
    }
    if (loop.empty() || next.at(loop.back()) != a) return std::nullopt;
    loops.push_back(std::move(loop));
  }
  return loops;
}

// The unrolled polygon to triangulate: points (in the chart), the patch's point each is
// (NO_INDEX for a new one; a point on a cut comes twice, a period apart, as one id), and
// the constrained edges between them.
struct Unrolled {
  std::vector<Point2> points;
  std::vector<Index> ids;
  std::vector<std::pair<int, int>> edges;
};

std::optional<CDT> unrolled_triangulation(const Unrolled& u) {
  CDT cdt;
  std::vector<CDT::Vertex_handle> handle;
  try {
    for (std::size_t i = 0; i < u.points.size(); ++i) {
      const CDT::Vertex_handle h = cdt.insert(u.points[i]);
      if (h->info().keep) return std::nullopt;  // two points at one place
      h->info().id = u.ids[i];
      h->info().keep = true;
      handle.push_back(h);
    }
    for (const auto& [a, b] : u.edges) cdt.insert_constraint(handle[a], handle[b]);
  } catch (const std::exception&) {  // crossing constraints
    return std::nullopt;
  }
  if (cdt.number_of_vertices() != u.points.size()) return std::nullopt;
  for (const auto& [a, b] : u.edges)
    if (!cdt.is_edge(handle[a], handle[b])) return std::nullopt;
  return cdt;
}

// A patch that wraps around the cylinder (a tube between two border loops, each once around
// the axis), cut along a line from a point A of one loop to the nearest in angle, B, of
// the other: the strip between its two copies a period apart, the cut's inner points at
// `size`, their ids new (appended to `mesh`, on the cylinder). The chart's reference is A's
// angle. nullopt for any other border.
std::optional<Unrolled> unrolled_tube(geometry::SurfaceMesh& mesh, const std::vector<std::vector<Index>>& loops,
                                      CylinderChart& chart, double size) {
  if (loops.size() != 2) return std::nullopt;
  const auto turns = [&](const std::vector<Index>& loop) {
    double sum = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      sum += std::remainder(chart.angle(mesh.points[loop[(i + 1) % loop.size()]]) - chart.angle(mesh.points[loop[i]]),
                            2.0 * M_PI);
    return sum / (2.0 * M_PI);
  };
  for (const auto& loop : loops)
    if (!(std::fabs(std::fabs(turns(loop)) - 1.0) < 1e-6)) return std::nullopt;
  // The cut: the pair of points nearest in angle (the first such pair in loop order).
  std::size_t ia = 0, ib = 0;
  double best = HUGE_VAL;
  for (std::size_t i = 0; i < loops[0].size(); ++i)
    for (std::size_t j = 0; j < loops[1].size(); ++j) {
      const double d = std::fabs(std::remainder(
          chart.angle(mesh.points[loops[0][i]]) - chart.angle(mesh.points[loops[1][j]]), 2.0 * M_PI));
      if (d < best) best = d, ia = i, ib = j;
    }
  chart.reference = chart.angle(mesh.points[loops[0][ia]]);
  const double period = 2.0 * M_PI * chart.radius;
  Unrolled u;
  // Each loop from its cut point around to its copy a period on, unrolled step by step.
  std::array<std::pair<int, int>, 2> ends;  // per loop: the cut point's two copies
  for (int l = 0; l < 2; ++l) {
    const std::vector<Index>& loop = loops[l];
    const std::size_t start = l == 0 ? ia : ib;
    Point2 at = chart.to2(mesh.points[loop[start]]);
    if (l == 0) at = Point2(0.0, at.y());
    ends[l].first = static_cast<int>(u.points.size());
    for (std::size_t k = 0; k <= loop.size(); ++k) {
      const Index v = loop[(start + k) % loop.size()];
      if (k > 0) {
        const Point2 q = chart.to2(mesh.points[v]);
        at = Point2(at.x() + std::remainder(q.x() - at.x(), period), q.y());
        u.edges.push_back({static_cast<int>(u.points.size()) - 1, static_cast<int>(u.points.size())});
      }
      u.points.push_back(at);
      u.ids.push_back(v);
    }
    ends[l].second = static_cast<int>(u.points.size()) - 1;
  }
  // Each loop goes once round the axis, the two opposite ways (the strip between them).
  const double shift0 = u.points[ends[0].second].x() - u.points[ends[0].first].x();
  const double shift1 = u.points[ends[1].second].x() - u.points[ends[1].first].x();
  if (!(std::fabs(std::fabs(shift0) - period) < 1e-6 * period) || !(std::fabs(shift0 + shift1) < 1e-6 * period))
    return std::nullopt;
  // The second loop moved a period back along its own way: it then spans the first's
  // span, between B's copy near A (x = 0, within half a period of it) and the one a period on.
  for (int i = ends[1].first; i <= ends[1].second; ++i) u.points[i] = Point2(u.points[i].x() - shift1, u.points[i].y());
  const int b_near = std::fabs(u.points[ends[1].first].x()) < std::fabs(u.points[ends[1].second].x())
                         ? ends[1].first
                         : ends[1].second;
  const int b_far = b_near == ends[1].first ? ends[1].second : ends[1].first;
  const Point2 a = u.points[ends[0].first], b = u.points[b_near];
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(CGAL::squared_distance(a, b)) / size)));
  int prev_near = ends[0].first, prev_far = ends[0].second;
  for (int k = 1; k <= n; ++k) {
    int here_near = b_near, here_far = b_far;
    if (k < n) {
      const Point2 p(a.x() + (b.x() - a.x()) * k / n, a.y() + (b.y() - a.y()) * k / n);
      const Index id = mesh.nb_points();
      mesh.points.push_back(chart.to3(p));
      here_near = static_cast<int>(u.points.size());
      u.points.push_back(p);
      u.ids.push_back(id);
      here_far = static_cast<int>(u.points.size());
      u.points.push_back(Point2(p.x() + shift0, p.y()));
      u.ids.push_back(id);
    }
    u.edges.push_back({prev_near, here_near});
    u.edges.push_back({prev_far, here_far});
    prev_near = here_near, prev_far = here_far;
  }
  return u;
}

// One cylinder patch: its new triangles (new points appended to `mesh`), or nullopt.
std::optional<std::vector<Triangle>> mesh_cylinder_patch(geometry::SurfaceMesh& mesh, const std::vector<Index>& tris,
                                                         const Cylinder& cyl, double size) {
  // Step 1: the chart, its reference angle off the patch (or at a cut across a tube), and
  // the unrolled border.
  std::optional<CylinderChart> chart = cylinder_frame(mesh, tris, cyl);
  if (!chart) return std::nullopt;
  const auto border = border_of(mesh, tris);
  if (!border || border->empty()) return std::nullopt;
  const std::optional<double> area = unrolled_area(mesh, tris, *chart);
  if (!area || *area == 0.0) return std::nullopt;
  chart->mirror = *area < 0.0;
  const Index old_points = mesh.nb_points();
  std::optional<CDT> cdt;
  if (const std::optional<double> reference = reference_off_gap(mesh, tris, *chart)) {
    chart->reference = *reference;
    cdt = border_triangulation(mesh, *chart, *border);
  } else if (const auto loops = border_loops(*border)) {
    if (const std::optional<Unrolled> strip = unrolled_tube(mesh, *loops, *chart, size)) cdt = unrolled_triangulation(*strip);
  }
  // Step 2: the domain; it must be the patch unrolled (same area).
  if (cdt) {
    mesh2d::mark_domain_by_nesting(*cdt);
    if (!(std::fabs(domain_area(*cdt) - std::fabs(*area)) <= 1e-6 * std::fabs(*area))) cdt.reset();
  }
  if (!cdt) {
    mesh.points.resize(old_points);  // a cut's points
    return std::nullopt;
  }
  // Step 3: frontal insertion, the border kept; step 4: the triangles, new points on the cylinder.
  mesh2d::frontal_refine(*cdt, [size](const Point2&) { return size; }, FRONTAL_ACCEPT);
  std::vector<Triangle> out = domain_triangles(*cdt, mesh, *chart);
  // A triangle across the strip (from a cut point to its own copy): a tube too thin for its size.
  const auto flat = [](const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; };
  if (std::any_of(out.begin(), out.end(), flat)) {
    mesh.points.resize(old_points);
    return std::nullopt;
  }
  return out;
}

// The patches' triangles replaced by those `mesh_patch(patch, its triangles)` makes (a
// patch for which it gives nullopt stays as it was). Returns the patches replaced.
std::set<Index> replace_patches(
    geometry::SurfaceMesh& mesh, const std::function<bool(Index)>& wanted,
    const std::function<std::optional<std::vector<Triangle>>(Index, const std::vector<Index>&)>& mesh_patch) {
  std::map<Index, std::vector<Index>> tris_of;
  for (Index t = 0; t < mesh.nb_triangles(); ++t)
    if (wanted(mesh.patch[t])) tris_of[mesh.patch[t]].push_back(t);
  std::set<Index> done;
  std::vector<char> dead(mesh.triangles.size(), 0);
  std::vector<std::pair<Index, Triangle>> made;
  for (const auto& [patch, tris] : tris_of) {
    geometry::check_stop();
    const auto triangles = mesh_patch(patch, tris);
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
  return replace_patches(
      mesh, [&](Index p) { return planar.count(p) > 0; },
      [&](Index patch, const std::vector<Index>& tris) { return mesh_planar_patch(mesh, tris, longest * size_of(patch)); });
}

std::set<Index> mesh_cylinder_patches(geometry::SurfaceMesh& mesh, const std::map<Index, Cylinder>& cylinders,
                                      const std::function<double(Index)>& size_of) {
  return replace_patches(
      mesh, [&](Index p) { return cylinders.count(p) > 0; },
      [&](Index patch, const std::vector<Index>& tris) {
        return mesh_cylinder_patch(mesh, tris, cylinders.at(patch), size_of(patch));
      });
}

}  // namespace crackmesh::surface
