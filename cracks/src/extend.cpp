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

namespace crackmesh::cracks {
namespace {

using geometry::CrackedSurface;
using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;

// The closest point to p on the closed polyline `loop`, and the segment it lies on.
struct Foot {
  Vec3 at;
  std::size_t segment = 0;
};
Foot closest_on_loop(const std::vector<Vec3>& loop, const Vec3& p) {
  Foot best{loop.front(), 0};
  double best_d2 = HUGE_VAL;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3 &a = loop[i], &b = loop[(i + 1) % loop.size()];
    const Vec3 q = a + geometry::closest_on_segment(p, a, b) * (b - a);
    const double d2 = geometry::squared_distance(p, q);
    if (d2 < best_d2) best_d2 = d2, best = {q, i};
  }
  return best;
}

// Per segment (a_i, a_i+1) of the old front: the direction ahead of it, away from the
// crack (from the third point of the upper crack triangle on the segment, across it).
std::vector<Vec3> ahead_of_segments(const CrackedSurface& s, Index k, const std::vector<Index>& front) {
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
  for (std::size_t i = 0; i < front.size(); ++i) {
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

// `front` turned to start nearest `start` and to run the way `along` points there.
std::vector<Vec3> aligned(std::vector<Vec3> front, const Vec3& start, const Vec3& along) {
  std::size_t first = 0;
  for (std::size_t i = 1; i < front.size(); ++i)
    if (geometry::squared_distance(front[i], start) < geometry::squared_distance(front[first], start)) first = i;
  std::rotate(front.begin(), front.begin() + static_cast<std::ptrdiff_t>(first), front.end());
  const Vec3 ahead = front[1] - front[0], behind = front.back() - front[0];
  if (geometry::dot(ahead, along) < geometry::dot(behind, along)) std::reverse(front.begin() + 1, front.end());
  return front;
}

// Triangles joining the closed rows a and b (point ids, a[0] and b[0] facing each other,
// both running the same way): one per point of either, advancing along the row whose
// next point makes the shorter diagonal.
void zip(const std::vector<Index>& a, const std::vector<Index>& b, const std::vector<Vec3>& points,
         std::vector<Triangle>& out) {
  const std::size_t n = a.size(), m = b.size();
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    const Index ai = a[i % n], an = a[(i + 1) % n], bj = b[j % m], bn = b[(j + 1) % m];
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
// yet, so such a front is refused, naming the point.
void check_inside(const CrackedSurface& s, std::size_t k, const FrontExtension& e, const std::vector<Vec3>& feet) {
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
  for (std::size_t i = 0; i < e.front.size(); ++i) {
    const Vec3& q = e.front[i];
    Vec3 lo = q, hi = q;
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(q[d], feet[i][d]) - reach, hi[d] = std::max(q[d], feet[i][d]) + reach;
    for (std::size_t t = 0; t < s.surface.triangles.size(); ++t) {
      if (s.crack[t] != NO_INDEX) continue;
      const auto& [blo, bhi] = boxes[t];
      if (blo.x > hi.x || blo.y > hi.y || blo.z > hi.z || bhi.x < lo.x || bhi.y < lo.y || bhi.z < lo.z) continue;
      const Triangle& tri = s.surface.triangles[t];
      const Vec3 &a = P[tri[0]], &b = P[tri[1]], &c = P[tri[2]];
      if (geometry::squared_distance_to_triangle(q, a, b, c) < reach * reach ||
          geometry::segment_triangle_intersect(feet[i], q, a, b, c))
        throw Error(ErrorCode::InvalidArgument,
                    "crack " + s.crack_names[k] + ": the new front reaches the body's surface at (" +
                        std::to_string(q.x) + ", " + std::to_string(q.y) + ", " + std::to_string(q.z) +
                        "): an embedded crack breaking through is not supported yet");
    }
  }
}

void check_extension(const CrackedSurface& s, std::size_t k, const FrontExtension& e) {
  const std::string name = "crack " + s.crack_names[k];
  if (!s.fronts[k].closed)
    throw Error(ErrorCode::UnsupportedFormat,
                name + ": extending a surface-breaking (open) front is not supported yet");
  if (e.front.size() < 3) throw Error(ErrorCode::InvalidArgument, name + ": the new front has fewer than 3 points");
  if (!(e.front_size > 0)) throw Error(ErrorCode::InvalidArgument, name + ": the band's front_size must be positive");
}

// Extends crack k: adds its band's points and triangles to `out`.
void extend_one(CrackedSurface& out, Index k, const FrontExtension& e, CrackExtension& result) {
  const std::string name = "crack " + out.crack_names[k];
  const std::vector<Index> old_ids = out.fronts[k].points;
  std::vector<Vec3> old_front;
  for (Index v : old_ids) old_front.push_back(out.surface.points[v]);
  const std::vector<Vec3> front = aligned(e.front, old_front[0], old_front[1] - old_front[0]);

  // The new front's points, their feet on the old front (each ahead of it), and the rows between.
  const std::vector<Vec3> ahead = ahead_of_segments(out, k, old_ids);
  std::vector<Vec3> feet;
  double widest = 0.0;
  for (const Vec3& q : front) {
    const Foot foot = closest_on_loop(old_front, q);
    feet.push_back(foot.at);
    const double d = geometry::distance(q, foot.at);
    auto where = [&] {
      return " (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ", " + std::to_string(q.z) + ")";
    };
    if (d < 1e-3 * e.front_size)
      throw Error(ErrorCode::InvalidArgument, name + ": the new front's point" + where() + " has not moved off the old front");
    if (!(geometry::dot(q - foot.at, ahead[foot.segment]) > 0))
      throw Error(ErrorCode::InvalidArgument,
                  name + ": the new front's point" + where() + " is not ahead of the old front (it lies over the crack)");
    widest = std::max(widest, d);
  }
  check_inside(out, k, FrontExtension{front, e.front_size}, feet);
  const int layers = std::max(1, static_cast<int>(std::lround(widest / e.front_size)));
  auto& P = out.surface.points;
  auto add_point = [&](const Vec3& p, std::int8_t side) {
    P.push_back(p);
    out.twin.push_back(NO_INDEX);
    out.point_side.push_back(side);
    return static_cast<Index>(P.size() - 1);
  };
  std::vector<std::vector<Index>> rows{old_ids};
  for (int j = 1; j <= layers; ++j) {
    const double t = static_cast<double>(j) / layers;
    std::vector<Index> row;
    for (std::size_t i = 0; i < front.size(); ++i)
      row.push_back(add_point(j == layers ? front[i] : feet[i] + t * (front[i] - feet[i]), j == layers ? 0 : 1));
    rows.push_back(std::move(row));
  }

  // Upper triangles, row by row, wound like the old upper faces.
  std::vector<Triangle> band;
  for (int j = 0; j < layers; ++j) zip(rows[j], rows[j + 1], P, band);
  if (upper_runs(out, k, old_ids[0], old_ids[1]))  // the band must run the shared edge the other way
    for (Triangle& t : band) std::swap(t[1], t[2]);

  // Twins: the old front's points and the rows' inner points.
  std::vector<Index> twin_of(P.size(), NO_INDEX);
  auto make_twin = [&](Index v) {
    const Index w = add_point(P[v], -1);
    out.twin[v] = w;
    out.twin[w] = v;
    out.point_side[v] = 1;
    twin_of.resize(P.size(), NO_INDEX);
    twin_of[v] = w;
  };
  for (int j = 0; j < layers; ++j)
    for (Index v : rows[j]) make_twin(v);
  // The old lower faces at the old front take its twins.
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
