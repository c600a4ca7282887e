// A crack extended to a new front (extend.h): rows of points between the fronts, zipped
// into triangles, twinned below.
#include "crackmesh/cracks/extend.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "mouth_recut.h"

namespace crackmesh::cracks {
namespace {

using geometry::CrackedSurface;
using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;

// The closest point to p on the polyline `line` (closed: a loop), and the segment it lies on.
struct Foot {
  Vec3 at;
  std::size_t segment = 0;
};
Foot closest_on_front(const std::vector<Vec3>& line, bool closed, const Vec3& p) {
  Foot best{line.front(), 0};
  double best_d2 = HUGE_VAL;
  const std::size_t segments = closed ? line.size() : line.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3 &a = line[i], &b = line[(i + 1) % line.size()];
    const Vec3 q = a + geometry::closest_on_segment(p, a, b) * (b - a);
    const double d2 = geometry::squared_distance(p, q);
    if (d2 < best_d2) best_d2 = d2, best = {q, i};
  }
  return best;
}

// Per segment (a_i, a_i+1) of the old front: the direction ahead of it, away from the
// crack (from the third point of the upper crack triangle on the segment, across it).
std::vector<Vec3> ahead_of_segments(const CrackedSurface& s, Index k, const std::vector<Index>& front, bool closed) {
  std::map<std::pair<Index, Index>, Index> third;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] != k || s.side[t] <= 0) continue;
    const Triangle& tri = s.surface.triangles[t];
    for (int i = 0; i < 3; ++i) {
      const Index a = tri[i], b = tri[(i + 1) % 3];
      third[{std::min(a, b), std::max(a, b)}] = tri[(i + 2) % 3];
    }
  }
  const auto& P = s.surface.points;
  std::vector<Vec3> ahead;
  for (std::size_t i = 0; i < (closed ? front.size() : front.size() - 1); ++i) {
    const Index a = front[i], b = front[(i + 1) % front.size()];
    const auto it = third.find({std::min(a, b), std::max(a, b)});
    if (it == third.end()) {
      ahead.push_back({0, 0, 0});
      continue;
    }
    const Vec3 e = geometry::normalized(P[b] - P[a]), inward = P[it->second] - P[a];
    ahead.push_back(-(inward - geometry::dot(inward, e) * e));
  }
  return ahead;
}

// `front` turned to start nearest `start` and to run the way `along` points there; an
// open front only reversed when its last point is the nearer one.
std::vector<Vec3> aligned(std::vector<Vec3> front, bool closed, const Vec3& start, const Vec3& along) {
  if (!closed) {
    if (geometry::squared_distance(front.back(), start) < geometry::squared_distance(front.front(), start))
      std::reverse(front.begin(), front.end());
    return front;
  }
  std::size_t first = 0;
  for (std::size_t i = 1; i < front.size(); ++i)
    if (geometry::squared_distance(front[i], start) < geometry::squared_distance(front[first], start)) first = i;
  std::rotate(front.begin(), front.begin() + static_cast<std::ptrdiff_t>(first), front.end());
  const Vec3 ahead = front[1] - front[0], behind = front.back() - front[0];
  if (geometry::dot(ahead, along) < geometry::dot(behind, along)) std::reverse(front.begin() + 1, front.end());
  return front;
}

// Triangles joining the rows a and b (point ids, a[0] and b[0] facing each other, both
// running the same way; closed rows wrap around, open ones end facing each other too): one
// per point of either, advancing along the row whose next point makes the shorter diagonal.
void zip(const std::vector<Index>& a, const std::vector<Index>& b, bool closed, const std::vector<Vec3>& points,
         std::vector<Triangle>& out) {
  const std::size_t n = closed ? a.size() : a.size() - 1, m = closed ? b.size() : b.size() - 1;
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    const Index ai = a[i % a.size()], an = a[(i + 1) % a.size()], bj = b[j % b.size()], bn = b[(j + 1) % b.size()];
    const bool advance_a =
        j == m || (i < n && geometry::squared_distance(points[an], points[bj]) <=
                                geometry::squared_distance(points[ai], points[bn]));
    if (advance_a) {
      out.push_back({ai, an, bj});
      ++i;
    } else {
      out.push_back({ai, bn, bj});
      ++j;
    }
  }
}

struct CrackPatches {
  Index upper = NO_INDEX, lower = NO_INDEX;
};

CrackPatches patches_of(const CrackedSurface& s, Index k) {
  CrackPatches p;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] != k) continue;
    (s.side[t] > 0 ? p.upper : p.lower) = s.surface.patch[t];
  }
  return p;
}

// Whether the upper crack faces of crack k run along (a, b) from a to b.
bool upper_runs(const CrackedSurface& s, Index k, Index a, Index b) {
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] != k || s.side[t] <= 0) continue;
    const Triangle& tri = s.surface.triangles[t];
    for (int i = 0; i < 3; ++i) {
      if (tri[i] == a && tri[(i + 1) % 3] == b) return true;
      if (tri[i] == b && tri[(i + 1) % 3] == a) return false;
    }
  }
  return false;
}

// A new front must stay inside the body: no point within half a front size of the body's
// surface (its faces off the cracks), and no segment from the old front to it crossing the
// surface. Breaking through (an embedded crack becoming a surface crack) is not supported
// yet, so such a front is refused, naming the point. An open front's ends lie on the
// surface, and the points next to them may come close to it.
void check_inside(const CrackedSurface& s, std::size_t k, const FrontExtension& e, bool closed,
                  const std::vector<Vec3>& feet) {
  const auto& P = s.surface.points;
  const double reach = 0.5 * e.front_size;
  std::vector<std::pair<Vec3, Vec3>> boxes;  // of the body's faces (empty for crack faces)
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    const Triangle& tri = s.surface.triangles[t];
    Vec3 lo = P[tri[0]], hi = P[tri[0]];
    for (Index v : tri)
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], P[v][d]), hi[d] = std::max(hi[d], P[v][d]);
    boxes.push_back({lo, hi});
  }
  const std::size_t m = e.front.size();
  for (std::size_t i = 0; i < m; ++i) {
    if (!closed && (i == 0 || i + 1 == m)) continue;
    const bool near_end = !closed && (i == 1 || i + 2 == m) && m > 3;
    const Vec3& q = e.front[i];
    // Next to an end the old front's closest point may be its end, on the surface: the
    // segment from the next point inward tells instead whether q has crossed it.
    const Vec3& from = near_end ? e.front[i == 1 ? 2 : m - 3] : feet[i];
    Vec3 lo = q, hi = q;
    for (int d = 0; d < 3; ++d) lo[d] = std::min(q[d], from[d]) - reach, hi[d] = std::max(q[d], from[d]) + reach;
    for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
      if (s.crack[t] != NO_INDEX) continue;
      const auto& [blo, bhi] = boxes[t];
      if (blo.x > hi.x || blo.y > hi.y || blo.z > hi.z || bhi.x < lo.x || bhi.y < lo.y || bhi.z < lo.z) continue;
      const Triangle& tri = s.surface.triangles[t];
      const Vec3 &a = P[tri[0]], &b = P[tri[1]], &c = P[tri[2]];
      if ((!near_end && geometry::squared_distance_to_triangle(q, a, b, c) < reach * reach) ||
          geometry::segment_triangle_intersect(from, q, a, b, c))
        throw Error(ErrorCode::InvalidArgument,
                    "crack " + s.crack_names[k] + ": the new front reaches the body's surface at (" +
                        std::to_string(q.x) + ", " + std::to_string(q.y) + ", " + std::to_string(q.z) +
                        (closed ? "): an embedded crack breaking through is not supported yet"
                                : "), away from its ends: a front breaking through another face is not supported"));
    }
  }
}

void check_extension(const CrackedSurface& s, std::size_t k, const FrontExtension& e) {
  const std::string name = "crack " + s.crack_names[k];
  if (e.front.size() < 3) throw Error(ErrorCode::InvalidArgument, name + ": the new front has fewer than 3 points");
  if (!(e.front_size > 0)) throw Error(ErrorCode::InvalidArgument, name + ": the band's front_size must be positive");
}

// Where the ray from `inner` through `end` first meets the body's surface (its faces off
// the cracks): the multiple t of (end - inner), HUGE_VAL if it does not, and the face.
struct RayHit {
  double t = HUGE_VAL;
  std::size_t triangle = 0;
};
RayHit ray_to_surface(const CrackedSurface& s, const Vec3& inner, const Vec3& end) {
  const auto& P = s.surface.points;
  const Vec3 d = end - inner;
  RayHit best;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] != NO_INDEX) continue;
    const Triangle& f = s.surface.triangles[t];
    const Vec3 e1 = P[f[1]] - P[f[0]], e2 = P[f[2]] - P[f[0]], pv = geometry::cross(d, e2);
    const double det = geometry::dot(e1, pv);
    if (std::fabs(det) < 1e-14 * geometry::squared_norm(e1) * geometry::norm(d)) continue;
    const Vec3 tv = inner - P[f[0]];
    const double u = geometry::dot(tv, pv) / det;
    if (u < -1e-9 || u > 1 + 1e-9) continue;
    const Vec3 qv = geometry::cross(tv, e1);
    const double v = geometry::dot(d, qv) / det;
    if (v < -1e-9 || u + v > 1 + 1e-9) continue;
    const double at = geometry::dot(e2, qv) / det;
    if (at > 1e-9 && at < best.t) best = {at, t};
  }
  return best;
}

// p moved onto the plane of the body's triangle t (a coordinate its corners share is kept
// exactly).
Vec3 onto_plane(const CrackedSurface& s, std::size_t t, const Vec3& p) {
  const auto& P = s.surface.points;
  const Triangle& f = s.surface.triangles[t];
  const Vec3 n = geometry::normalized(geometry::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]));
  return p - geometry::dot(p - P[f[0]], n) * n;
}

// An open front's ends put onto the body's surface: each end moved along the line from its
// neighbour through it to where that line meets the surface (extended or clipped), and the
// end segment then kept between half and one and a half front sizes long.
void ends_onto_surface(const CrackedSurface& s, const std::string& name, std::vector<Vec3>& front, double h) {
  for (int end = 0; end < 2; ++end) {
    if (end == 1) std::reverse(front.begin(), front.end());
    const RayHit hit = ray_to_surface(s, front[1], front[0]);
    const double reach = geometry::distance(front[1], front[0]);
    if (!(hit.t * reach < reach + 3.0 * h))
      throw Error(ErrorCode::InvalidArgument,
                  name + ": the new front's end (" + std::to_string(front[0].x) + ", " + std::to_string(front[0].y) +
                      ", " + std::to_string(front[0].z) +
                      ") does not reach the body's surface within three front sizes along its last segment");
    front[0] = onto_plane(s, hit.triangle, front[1] + hit.t * (front[0] - front[1]));
    const double last = geometry::distance(front[0], front[1]);
    if (last < 0.5 * h && front.size() > 3)
      front.erase(front.begin() + 1);
    else if (last > 1.5 * h)
      front.insert(front.begin() + 1, 0.5 * (front[0] + front[1]));
    if (end == 1) std::reverse(front.begin(), front.end());
  }
}

// The closest point to p on the body's faces near it (on the plane of the nearest face).
Vec3 onto_body(const CrackedSurface& s, const Vec3& p) {
  const auto& P = s.surface.points;
  double best = HUGE_VAL;
  std::size_t at = 0;
  for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
    if (s.crack[t] != NO_INDEX) continue;
    const Triangle& f = s.surface.triangles[t];
    const double d = geometry::squared_distance_to_triangle(p, P[f[0]], P[f[1]], P[f[2]]);
    if (d < best) best = d, at = t;
  }
  return onto_plane(s, at, p);
}

// Step 1: the new front, aligned with the old one (an open one's ends on the surface).
std::vector<Vec3> new_front_of(const CrackedSurface& s, Index k, const FrontExtension& e) {
  const std::string name = "crack " + s.crack_names[k];
  const auto& old = s.fronts[k];
  const Vec3 &first = s.surface.points[old.points[0]], &second = s.surface.points[old.points[1]];
  std::vector<Vec3> front = aligned(e.front, old.closed, first, second - first);
  if (!old.closed) ends_onto_surface(s, name, front, e.front_size);
  return front;
}

// Step 2: each new front point's foot on the old front (an open front's ends on the old
// ends), checked to be ahead of it; the widest advance.
std::vector<Vec3> feet_on_old_front(const CrackedSurface& s, Index k, const std::vector<Vec3>& front, double h,
                                    double& widest) {
  const std::string name = "crack " + s.crack_names[k];
  const auto& old = s.fronts[k];
  std::vector<Vec3> old_front;
  for (Index v : old.points) old_front.push_back(s.surface.points[v]);
  const std::vector<Vec3> ahead = ahead_of_segments(s, k, old.points, old.closed);
  std::vector<Vec3> feet;
  widest = 0.0;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const Vec3& q = front[i];
    Foot foot = closest_on_front(old_front, old.closed, q);
    if (!old.closed && i == 0) foot = {old_front.front(), 0};
    if (!old.closed && i + 1 == front.size()) foot = {old_front.back(), old_front.size() - 2};
    feet.push_back(foot.at);
    const double d = geometry::distance(q, foot.at);
    auto where = [&] {
      return " (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ", " + std::to_string(q.z) + ")";
    };
    if (d < 1e-3 * h)
      throw Error(ErrorCode::InvalidArgument, name + ": the new front's point" + where() + " has not moved off the old front");
    if (!(geometry::dot(q - foot.at, ahead[foot.segment]) > 0))
      throw Error(ErrorCode::InvalidArgument,
                  name + ": the new front's point" + where() + " is not ahead of the old front (it lies over the crack)");
    widest = std::max(widest, d);
  }
  check_inside(s, k, FrontExtension{front, h}, old.closed, feet);
  return feet;
}

Index add_point(CrackedSurface& out, const Vec3& p, std::int8_t side) {
  out.surface.points.push_back(p);
  out.twin.push_back(NO_INDEX);
  out.point_side.push_back(side);
  return static_cast<Index>(out.surface.points.size() - 1);
}

// Step 3: rows of points from the old front (row 0, its ids) to the new one (the last
// row), each new front point's row running from its foot straight to it; an open front's
// row ends stay on the body's surface (the new stretch of the mouth).
std::vector<std::vector<Index>> rows_between(CrackedSurface& out, Index k, const std::vector<Vec3>& front,
                                             const std::vector<Vec3>& feet, int layers) {
  const bool closed = out.fronts[k].closed;
  std::vector<std::vector<Index>> rows{out.fronts[k].points};
  for (int j = 1; j <= layers; ++j) {
    const double t = static_cast<double>(j) / layers;
    std::vector<Index> row;
    for (std::size_t i = 0; i < front.size(); ++i) {
      Vec3 p = j == layers ? front[i] : feet[i] + t * (front[i] - feet[i]);
      if (!closed && j < layers && (i == 0 || i + 1 == front.size())) p = onto_body(out, p);
      row.push_back(add_point(out, p, j == layers ? 0 : 1));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// Step 4: the band's triangles between the rows on both sides; every point of the rows but
// the last gets its twin, which the lower faces take (the old lower faces at the old front
// too).
void add_band(CrackedSurface& out, Index k, const std::vector<std::vector<Index>>& rows, CrackExtension& result) {
  const bool closed = out.fronts[k].closed;
  const std::vector<Index>& old_ids = rows.front();
  const int layers = static_cast<int>(rows.size()) - 1;
  auto& P = out.surface.points;
  // Upper triangles, row by row, wound like the old upper faces.
  std::vector<Triangle> band;
  for (int j = 0; j < layers; ++j) zip(rows[j], rows[j + 1], closed, P, band);
  if (upper_runs(out, k, old_ids[0], old_ids[1]))  // the band must run the shared edge the other way
    for (Triangle& t : band) std::swap(t[1], t[2]);

  std::vector<Index> twin_of(P.size(), NO_INDEX);
  for (int j = 0; j < layers; ++j)
    for (Index v : rows[j]) {
      const Index w = add_point(out, P[v], -1);
      out.twin[v] = w;
      out.twin[w] = v;
      out.point_side[v] = 1;
      twin_of.resize(P.size(), NO_INDEX);
      twin_of[v] = w;
    }
  const std::set<Index> old_set(old_ids.begin(), old_ids.end());
  for (std::size_t t = 0; t < out.surface.triangles.size(); ++t)
    if (out.crack[t] == k && out.side[t] < 0)
      for (Index& v : out.surface.triangles[t])
        if (old_set.count(v)) v = twin_of[v];

  const CrackPatches patch = patches_of(out, k);
  for (const Triangle& t : band) {
    out.surface.triangles.push_back(t);
    out.surface.patch.push_back(patch.upper);
    out.side.push_back(1);
    out.crack.push_back(k);
    result.band.push_back({P[t[0]], P[t[1]], P[t[2]]});
  }
  for (const Triangle& t : band) {
    auto lower = [&](Index v) { return twin_of[v] != NO_INDEX ? twin_of[v] : v; };
    out.surface.triangles.push_back({lower(t[0]), lower(t[2]), lower(t[1])});
    out.surface.patch.push_back(patch.lower);
    out.side.push_back(-1);
    out.crack.push_back(k);
  }
}

// Extends crack k: adds its band's points and triangles to `out`; an open front's mouth
// grows along the body's faces, re-cut around its new stretches.
void extend_one(CrackedSurface& out, Index k, const FrontExtension& e, CrackExtension& result) {
  const std::vector<Vec3> front = new_front_of(out, k, e);
  double widest = 0.0;
  const std::vector<Vec3> feet = feet_on_old_front(out, k, front, e.front_size, widest);
  const int layers = std::max(1, static_cast<int>(std::lround(widest / e.front_size)));
  const std::vector<std::vector<Index>> rows = rows_between(out, k, front, feet, layers);
  add_band(out, k, rows, result);
  if (!out.fronts[k].closed)
    for (int end = 0; end < 2; ++end) {
      std::vector<Index> mouth;
      for (const auto& row : rows) mouth.push_back(end == 0 ? row.front() : row.back());
      for (const auto& t : detail::recut_mouth(out, out.crack_names[k], mouth, e.front_size)) result.band.push_back(t);
    }
  out.fronts[k].points = rows.back();
  result.layers[k] = layers;
}

}  // namespace

CrackExtension extend_cracks(const CrackedSurface& state, const std::vector<FrontExtension>& extensions) {
  CrackExtension result;
  result.boundary = state;
  result.layers.assign(state.crack_names.size(), 0);
  for (std::size_t k = 0; k < extensions.size() && k < state.crack_names.size(); ++k) {
    if (extensions[k].front.empty()) continue;
    check_extension(state, k, extensions[k]);
    extend_one(result.boundary, static_cast<Index>(k), extensions[k], result);
  }
  return result;
}

}  // namespace crackmesh::cracks
