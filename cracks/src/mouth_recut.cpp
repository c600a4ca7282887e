// A surface crack's mouth lengthened (mouth_recut.h): the region around the new stretch
// chosen, re-meshed in its plane with the mouth as constraints, its triangles put on the
// crack's sides.
#include "mouth_recut.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "mesh_2d.h"

namespace crackmesh::cracks::detail {
namespace {

using mesh2d::CDT;
using mesh2d::GradedCriteria;
using mesh2d::K2;
using mesh2d::Point2;
using mesh2d::refine_keeping;
using mesh2d::VertexInfo;

using geometry::CrackedSurface;
using geometry::edge_key;
using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;

// The id a point goes by in the re-cut: its upper id for a twin on the lower side.
Index key_of(const CrackedSurface& s, Index v) { return s.point_side[v] < 0 && s.twin[v] != NO_INDEX ? s.twin[v] : v; }

struct Region {
  std::vector<Index> triangles;
  Index patch = NO_INDEX;
};

// Step 1: the body triangles of the face at the mouth's first point within 1.5 front
// sizes of the mouth.
Region select_region(const CrackedSurface& s, const std::string& crack, const std::vector<Index>& mouth, double h) {
  const auto& P = s.surface.points;
  const auto& T = s.surface.triangles;
  Region r;
  std::set<Index> patches;
  for (std::size_t t = 0; t < T.size(); ++t)
    if (s.crack[t] == NO_INDEX)
      for (Index v : T[t])
        if (key_of(s, v) == mouth.front()) patches.insert(s.surface.patch[t]);
  if (patches.size() != 1)
    throw Error(ErrorCode::InvalidArgument,
                "crack " + crack + ": " +
                    (patches.empty() ? std::string("its front's end is not on the body's surface")
                                     : "its front's end lies on a border between faces; a mouth growing along or "
                                       "across a face border is not supported"));
  r.patch = *patches.begin();
  std::vector<Vec3> samples;
  for (std::size_t i = 0; i + 1 < mouth.size(); ++i) {
    const Vec3 &a = P[mouth[i]], &b = P[mouth[i + 1]];
    const int n = std::max(1, static_cast<int>(std::ceil(4.0 * geometry::distance(a, b) / h)));
    for (int j = 0; j < n; ++j) samples.push_back(a + (static_cast<double>(j) / n) * (b - a));
  }
  samples.push_back(P[mouth.back()]);
  Vec3 lo = samples.front(), hi = lo;
  for (const Vec3& q : samples)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], q[d]), hi[d] = std::max(hi[d], q[d]);
  const double reach = 1.5 * h;
  for (std::size_t t = 0; t < T.size(); ++t) {
    if (s.crack[t] != NO_INDEX || s.surface.patch[t] != r.patch) continue;
    const Vec3 &a = P[T[t][0]], &b = P[T[t][1]], &c = P[T[t][2]];
    bool off = false;
    for (int d = 0; d < 3 && !off; ++d)
      off = std::min({a[d], b[d], c[d]}) > hi[d] + reach || std::max({a[d], b[d], c[d]}) < lo[d] - reach;
    if (off) continue;
    for (const Vec3& q : samples)
      if (geometry::squared_distance_to_triangle(q, a, b, c) < reach * reach) {
        r.triangles.push_back(static_cast<Index>(t));
        break;
      }
  }
  return r;
}

// The region's mean plane, axes (e1, e2, n) right-handed, n its triangles' outward normal.
struct Chart {
  Vec3 origin, e1, e2, n;
  Point2 to2(const Vec3& p) const { return {dot(p - origin, e1), dot(p - origin, e2)}; }
};

Chart chart_of(const CrackedSurface& s, const Region& r) {
  const auto& P = s.surface.points;
  Vec3 normal{0, 0, 0}, centre{0, 0, 0};
  for (Index t : r.triangles) {
    const Triangle& f = s.surface.triangles[t];
    normal = normal + cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]);
    centre = centre + (P[f[0]] + P[f[1]] + P[f[2]]) / 3.0;
  }
  Chart c;
  c.origin = centre / static_cast<double>(r.triangles.size());
  c.n = geometry::normalized(normal);
  const Vec3 any = std::fabs(c.n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  c.e1 = geometry::normalized(any - dot(any, c.n) * c.n);
  c.e2 = cross(c.n, c.e1);
  return c;
}

// Barycentric coordinates of p in the 2D triangle (a, b, c); all >= -tol inside.
std::array<double, 3> barycentric(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (d == 0) return {-1, -1, -1};
  const double l1 = ((b.x() - p.x()) * (c.y() - p.y()) - (c.x() - p.x()) * (b.y() - p.y())) / d;
  const double l2 = ((c.x() - p.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (c.y() - p.y())) / d;
  return {l1, l2, 1.0 - l1 - l2};
}

// The region's old triangles in the chart, to lift new points onto and to tell whether a
// point lies on the face.
class OldSurface {
 public:
  OldSurface(const CrackedSurface& s, const Region& r, const Chart& c) : s_(s) {
    for (Index t : r.triangles) {
      const Triangle& f = s.surface.triangles[t];
      flat_.push_back({c.to2(s.surface.points[f[0]]), c.to2(s.surface.points[f[1]]), c.to2(s.surface.points[f[2]])});
      tris_.push_back(f);
    }
  }
  // The point of the old surface over p, if p lies over it (within tol in barycentric terms).
  bool lift(const Point2& p, Vec3& out, double tol = 1e-9) const {
    double best = -HUGE_VAL;
    std::size_t at = 0;
    std::array<double, 3> l_at{};
    for (std::size_t i = 0; i < flat_.size(); ++i) {
      const auto l = barycentric(p, flat_[i][0], flat_[i][1], flat_[i][2]);
      const double worst = std::min({l[0], l[1], l[2]});
      if (worst > best) best = worst, at = i, l_at = l;
    }
    if (best < -tol) return false;
    const auto& P = s_.surface.points;
    const Vec3& o = P[tris_[at][0]];  // so that a coordinate the corners share is kept exactly
    out = o + l_at[1] * (P[tris_[at][1]] - o) + l_at[2] * (P[tris_[at][2]] - o);
    return true;
  }

 private:
  const CrackedSurface& s_;
  std::vector<std::array<Point2, 3>> flat_;
  std::vector<Triangle> tris_;
};

// Step 2: the mouth's points must lie on the face (over the region, and on its old
// triangles in space).
void check_mouth_on_face(const CrackedSurface& s, const std::string& crack, const std::vector<Index>& mouth,
                         const Chart& chart, const OldSurface& old, double h) {
  for (std::size_t i = 1; i < mouth.size(); ++i) {
    const Vec3& p = s.surface.points[mouth[i]];
    Vec3 on;
    if (!old.lift(chart.to2(p), on, 1e-6) || geometry::distance(on, p) > 0.05 * h)
      throw Error(ErrorCode::InvalidArgument, "crack " + crack + ": its mouth would leave the face it lies on at (" +
                                                  std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                                                  std::to_string(p.z) +
                                                  "); a mouth growing across a face border is not supported");
  }
}

// The outward-normal sum of the upper crack faces at each point (the crack's normal there,
// pointing to its upper side, is minus its direction).
std::map<Index, Vec3> upper_normals(const CrackedSurface& s) {
  std::map<Index, Vec3> n;
  const auto& P = s.surface.points;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] == NO_INDEX || s.side[t] <= 0) continue;
    const Triangle& f = s.surface.triangles[t];
    const Vec3 m = cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]);
    for (Index v : f) {
      if (s.twin[v] == NO_INDEX) continue;
      auto [it, fresh] = n.try_emplace(v, m);
      if (!fresh) it->second = it->second + m;
    }
  }
  return n;
}

struct Recut {
  CDT cdt;
  std::set<std::uint64_t> mouth_edges;  // by key ids: the constraints the crack opens along
  std::vector<Point2> seeds;            // outside the region, beside its border
  std::vector<K2::Segment_2> mouth_segments;
  std::vector<std::pair<Vec3, Vec3>> mouth_ends;  // each mouth segment's ends in space
};

// Step 3: the constrained triangulation of the region's border, the old mouth in it, and
// the new mouth; inner points are left out.
void triangulate(const CrackedSurface& s, const Region& r, const Chart& chart, const std::vector<Index>& mouth,
                 Recut& out) {
  std::set<std::uint64_t> crack_edges;  // edges of upper crack faces (all of them key ids)
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t)
    if (s.crack[t] != NO_INDEX && s.side[t] > 0)
      for (int i = 0; i < 3; ++i)
        crack_edges.insert(edge_key(s.surface.triangles[t][i], s.surface.triangles[t][(i + 1) % 3]));
  std::map<std::uint64_t, int> uses;
  std::map<std::uint64_t, std::pair<Index, Index>> directed;
  for (Index t : r.triangles)
    for (int i = 0; i < 3; ++i) {
      const Index a = key_of(s, s.surface.triangles[t][i]), b = key_of(s, s.surface.triangles[t][(i + 1) % 3]);
      ++uses[edge_key(a, b)];
      directed[edge_key(a, b)] = {a, b};
    }
  std::map<Index, CDT::Vertex_handle> handle;
  auto vertex = [&](Index id) {
    auto it = handle.find(id);
    if (it != handle.end()) return it->second;
    CDT::Vertex_handle v = out.cdt.insert(chart.to2(s.surface.points[id]));
    v->info().id = id;
    v->info().keep = true;
    handle[id] = v;
    return v;
  };
  std::vector<std::pair<Index, Index>> constraints;
  for (const auto& [key, n] : uses) {
    const auto [a, b] = directed[key];
    const bool mouth_edge = crack_edges.count(key) > 0;
    if (n == 1) {
      const Point2 pa = chart.to2(s.surface.points[a]), pb = chart.to2(s.surface.points[b]);
      const double dx = pb.x() - pa.x(), dy = pb.y() - pa.y();
      out.seeds.emplace_back(0.5 * (pa.x() + pb.x()) + 1e-4 * dy, 0.5 * (pa.y() + pb.y()) - 1e-4 * dx);
    }
    if (n == 1 || mouth_edge) constraints.push_back({a, b});
    if (mouth_edge) out.mouth_edges.insert(key);
  }
  for (std::size_t i = 0; i + 1 < mouth.size(); ++i) {
    constraints.push_back({mouth[i], mouth[i + 1]});
    out.mouth_edges.insert(edge_key(mouth[i], mouth[i + 1]));
  }
  for (const auto& [a, b] : constraints) {
    const CDT::Vertex_handle va = vertex(a), vb = vertex(b);
    if (va->info().id != a || vb->info().id != b)
      throw Error(ErrorCode::MeshingFailed, "two points of the mouth coincide in the face around it");
    out.cdt.insert_constraint(va, vb);
    if (out.mouth_edges.count(edge_key(a, b))) {
      out.mouth_segments.emplace_back(chart.to2(s.surface.points[a]), chart.to2(s.surface.points[b]));
      out.mouth_ends.emplace_back(s.surface.points[a], s.surface.points[b]);
    }
  }
}

// A refinement point on a mouth segment goes on that segment in space, between its ends (on
// the crack's own surface: a planar crack's mouth points stay in its plane to the bit, which
// a lift onto the old triangles does not keep).
bool on_mouth(const Recut& r, const Point2& q, Vec3& out) {
  for (std::size_t k = 0; k < r.mouth_segments.size(); ++k) {
    const K2::Segment_2& m = r.mouth_segments[k];
    const double length2 = m.squared_length();
    if (!(length2 > 0.0) || CGAL::squared_distance(q, m) > 1e-20 * length2) continue;
    const double t = std::clamp(((q.x() - m.source().x()) * (m.target().x() - m.source().x()) +
                                 (q.y() - m.source().y()) * (m.target().y() - m.source().y())) /
                                    length2,
                                0.0, 1.0);
    const auto& [a, b] = r.mouth_ends[k];
    out = a + t * (b - a);
    return true;
  }
  return false;
}

// Step 5: which side of the crack each triangle at a mouth point is on. Around each such
// point the triangles fall into sectors between the mouth's edges; each sector's side is
// the sign of its triangles' summed height over the crack there.
using Sides = std::map<std::pair<CDT::Face_handle, Index>, bool>;  // (face, point) -> lower side
Sides sides_at_mouth(const CrackedSurface& s, const Recut& r, const std::map<Index, Vec3>& normals,
                     const std::vector<Vec3>& lifted_centre, const std::map<CDT::Face_handle, int>& face_index) {
  Sides lower;
  for (auto v = r.cdt.finite_vertices_begin(); v != r.cdt.finite_vertices_end(); ++v) {
    const Index id = v->info().id;
    if (id < 0 || s.twin[id] == NO_INDEX) continue;
    const auto nit = normals.find(id);
    const Vec3 up = nit == normals.end() ? Vec3{0, 0, 0} : -nit->second;
    std::vector<CDT::Face_handle> faces;
    auto fc = r.cdt.incident_faces(v), done = fc;
    do
      if (!r.cdt.is_infinite(fc) && fc->is_in_domain()) faces.push_back(fc);
    while (++fc != done);
    // Union of faces across edges at v that are not mouth edges.
    std::vector<std::size_t> group(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) group[i] = i;
    auto find = [&](std::size_t i) {
      while (group[i] != i) i = group[i] = group[group[i]];
      return i;
    };
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (std::size_t j = i + 1; j < faces.size(); ++j) {
        int shared = -1;
        for (int k = 0; k < 3; ++k)
          if (faces[i]->neighbor(k) == faces[j]) shared = k;
        if (shared < 0) continue;
        const Index a = faces[i]->vertex(CDT::cw(shared))->info().id, b = faces[i]->vertex(CDT::ccw(shared))->info().id;
        if (a >= 0 && b >= 0 && r.mouth_edges.count(edge_key(a, b))) continue;
        group[find(i)] = find(j);
      }
    std::map<std::size_t, double> height;
    for (std::size_t i = 0; i < faces.size(); ++i)
      height[find(i)] += dot(lifted_centre[face_index.at(faces[i])] - s.surface.points[id], up);
    for (std::size_t i = 0; i < faces.size(); ++i) lower[{faces[i], id}] = height[find(i)] < 0.0;
  }
  return lower;
}

}  // namespace

std::vector<std::array<Vec3, 3>> recut_mouth(CrackedSurface& s, const std::string& crack,
                                             const std::vector<Index>& mouth, double h) {
  const Region region = select_region(s, crack, mouth, h);
  const Chart chart = chart_of(s, region);
  const OldSurface old(s, region, chart);
  check_mouth_on_face(s, crack, mouth, chart, old, h);

  // Steps 3-4: triangulate, then refine graded from the mouth.
  Recut r;
  try {
    triangulate(s, region, chart, mouth, r);
    auto size = [&](const Point2& p) {
      double d = HUGE_VAL;
      for (const K2::Segment_2& m : r.mouth_segments) d = std::min(d, CGAL::squared_distance(p, m));
      return h + 0.3 * std::sqrt(d);
    };
    refine_keeping(r.cdt, GradedCriteria(r.cdt, size, nullptr), r.seeds);
  } catch (const CGAL::Failure_exception& e) {
    throw Error(ErrorCode::MeshingFailed, "crack " + crack + ": re-cutting the body's faces around its mouth failed");
  }

  // The new triangles' points: refinement points lifted onto the old surface.
  std::vector<CDT::Face_handle> faces;
  std::map<CDT::Face_handle, int> face_index;
  std::vector<Vec3> centre;
  auto& P = s.surface.points;
  for (auto f = r.cdt.finite_faces_begin(); f != r.cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      VertexInfo& info = f->vertex(i)->info();
      if (info.id >= 0) continue;
      Vec3 p;
      if (!on_mouth(r, f->vertex(i)->point(), p) && !old.lift(f->vertex(i)->point(), p, 1e-6))
        p = chart.origin + f->vertex(i)->point().x() * chart.e1 + f->vertex(i)->point().y() * chart.e2;
      info.id = static_cast<Index>(P.size());
      P.push_back(p);
      s.twin.push_back(NO_INDEX);
      s.point_side.push_back(0);
    }
    face_index[f] = static_cast<int>(faces.size());
    faces.push_back(f);
    centre.push_back((P[f->vertex(0)->info().id] + P[f->vertex(1)->info().id] + P[f->vertex(2)->info().id]) / 3.0);
  }
  const Sides lower = sides_at_mouth(s, r, upper_normals(s), centre, face_index);

  // Step 6: the region's triangles replaced.
  std::vector<std::array<Vec3, 3>> replaced;
  std::vector<char> erase(s.surface.triangles.size(), 0);
  for (Index t : region.triangles) {
    erase[t] = 1;
    const Triangle& f = s.surface.triangles[t];
    replaced.push_back({P[f[0]], P[f[1]], P[f[2]]});
  }
  std::vector<Triangle> triangles;
  std::vector<Index> patch, on_crack;
  std::vector<std::int8_t> side;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (erase[t]) continue;
    triangles.push_back(s.surface.triangles[t]);
    patch.push_back(s.surface.patch[t]);
    side.push_back(s.side[t]);
    on_crack.push_back(s.crack[t]);
  }
  for (const CDT::Face_handle f : faces) {
    Triangle g;
    for (int i = 0; i < 3; ++i) {
      const Index id = f->vertex(i)->info().id;
      const auto it = lower.find({f, id});
      g[i] = it != lower.end() && it->second ? s.twin[id] : id;
    }
    triangles.push_back(g);
    patch.push_back(region.patch);
    side.push_back(0);
    on_crack.push_back(NO_INDEX);
  }
  s.surface.triangles = std::move(triangles);
  s.surface.patch = std::move(patch);
  s.side = std::move(side);
  s.crack = std::move(on_crack);
  return replaced;
}

}  // namespace crackmesh::cracks::detail
