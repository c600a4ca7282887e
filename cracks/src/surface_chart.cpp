// An open crack surface as a height field over its mean plane (see surface_chart.h).
#include "surface_chart.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "crackmesh/geometry/error.h"

namespace crackmesh::cracks::detail {
namespace {

using geometry::Error;
using geometry::ErrorCode;
using geometry::Index;

// The steepest a triangle may turn from the mean plane: a height field over the plane
// must not come near the vertical.
constexpr double MIN_COS = 0.2;  // about 78 degrees

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Whether the closed plane segments [p, q] and [r, s] meet.
bool segments_meet(const std::array<double, 2>& p, const std::array<double, 2>& q, const std::array<double, 2>& r,
                   const std::array<double, 2>& s) {
  auto side = [](const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    const double d = cross2(b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
    return (d > 0) - (d < 0);
  };
  const int d1 = side(p, q, r), d2 = side(p, q, s), d3 = side(r, s, p), d4 = side(r, s, q);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto within = [](const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
           c[1] <= std::max(a[1], b[1]);
  };
  return (d1 == 0 && within(p, q, r)) || (d2 == 0 && within(p, q, s)) || (d3 == 0 && within(r, s, p)) ||
         (d4 == 0 && within(r, s, q));
}

}  // namespace

SurfaceChart::SurfaceChart(const CrackSurface& surface, const std::string& who) {
  const geometry::SurfaceMesh& m = surface.mesh;
  points_ = m.points;
  triangles_ = m.triangles;
  Vec3 sum{0, 0, 0}, centre{0, 0, 0};
  double area = 0.0;
  for (const geometry::Triangle& t : triangles_) {
    const Vec3 a = points_[t[0]], b = points_[t[1]], c = points_[t[2]];
    const Vec3 w = cross(b - a, c - a);
    sum += w;
    centre += (0.5 * geometry::norm(w) / 3.0) * (a + b + c);
    area += 0.5 * geometry::norm(w);
  }
  if (!(geometry::norm(sum) > 0.0) || !(area > 0.0))
    throw Error(ErrorCode::InvalidArgument, who + ": its surface has no mean plane (it turns back on itself)");
  n = geometry::normalized(sum);
  origin = centre / area;
  e1 = geometry::any_normal_to(n);
  e2 = cross(n, e1);
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const geometry::Triangle& f = triangles_[t];
    const Vec3 w = geometry::normalized(cross(points_[f[1]] - points_[f[0]], points_[f[2]] - points_[f[0]]));
    normals_.push_back(w);
    if (!(dot(w, n) > MIN_COS))
      throw Error(ErrorCode::InvalidArgument,
                  who + ": its surface is not a height field over its mean plane (triangle " + std::to_string(t) +
                      " turns " + std::to_string(static_cast<int>(std::lround(std::acos(std::clamp(dot(w, n), -1.0, 1.0)) *
                                                                            180.0 / M_PI))) +
                      " degrees from it, more than 78); a crack that breaks the surface must be one");
  }
  for (const Vec3& p : points_) plane_.push_back({x(p), y(p)});

  // The border, in the triangles' winding: counterclockwise about n.
  std::map<std::pair<Index, Index>, std::size_t> directed;
  for (std::size_t t = 0; t < triangles_.size(); ++t)
    for (int k = 0; k < 3; ++k) directed[{triangles_[t][k], triangles_[t][(k + 1) % 3]}] = t;
  const std::vector<Index>& loop = surface.front.points;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Index a = loop[k], b = loop[(k + 1) % loop.size()];
    auto it = directed.find({a, b});
    if (it == directed.end())
      throw Error(ErrorCode::InvalidArgument, who + ": its border does not follow its triangles' winding");
    border_.push_back(points_[a]);
    border_plane_.push_back(plane_[a]);
    border_triangle_.push_back(it->second);
  }
  const std::size_t nb = border_plane_.size();
  for (std::size_t i = 0; i < nb; ++i)
    for (std::size_t j = i + 2; j < nb; ++j) {
      if (i == 0 && j == nb - 1) continue;  // neighbours across the loop's start
      if (segments_meet(border_plane_[i], border_plane_[i + 1], border_plane_[j], border_plane_[(j + 1) % nb]))
        throw Error(ErrorCode::InvalidArgument,
                    who + ": its border crosses itself seen along its mean normal (border edges " + std::to_string(i) +
                        " and " + std::to_string(j) + "); the surface must be a height field over its mean plane");
    }

  // The grid of triangles.
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (const auto& p : plane_)
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  extent_ = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  lo_[0] = lo[0];
  lo_[1] = lo[1];
  cell_ = std::max(std::sqrt((hi[0] - lo[0]) * (hi[1] - lo[1]) / static_cast<double>(triangles_.size())),
                   1e-9 * extent_);
  nx_ = std::clamp<std::size_t>(static_cast<std::size_t>((hi[0] - lo[0]) / cell_) + 1, 1, 1024);
  ny_ = std::clamp<std::size_t>(static_cast<std::size_t>((hi[1] - lo[1]) / cell_) + 1, 1, 1024);
  cell_ = std::max((hi[0] - lo[0]) / static_cast<double>(nx_), (hi[1] - lo[1]) / static_cast<double>(ny_)) *
          (1.0 + 1e-12);
  cell_ = std::max(cell_, 1e-9 * extent_);
  std::vector<std::vector<std::size_t>> cells(nx_ * ny_);
  auto cell_of = [&](double v, int axis, std::size_t count) {
    const double c = std::floor((v - lo_[axis]) / cell_);
    return static_cast<std::size_t>(std::clamp(c, 0.0, static_cast<double>(count - 1)));
  };
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    double tl[2] = {HUGE_VAL, HUGE_VAL}, th[2] = {-HUGE_VAL, -HUGE_VAL};
    for (Index v : triangles_[t])
      for (int k = 0; k < 2; ++k) {
        tl[k] = std::min(tl[k], plane_[v][k]);
        th[k] = std::max(th[k], plane_[v][k]);
      }
    for (std::size_t j = cell_of(tl[1], 1, ny_); j <= cell_of(th[1], 1, ny_); ++j)
      for (std::size_t i = cell_of(tl[0], 0, nx_); i <= cell_of(th[0], 0, nx_); ++i) cells[j * nx_ + i].push_back(t);
  }
  cell_start_.push_back(0);
  for (const auto& c : cells) {
    cell_triangles_.insert(cell_triangles_.end(), c.begin(), c.end());
    cell_start_.push_back(cell_triangles_.size());
  }
}

std::array<double, 3> SurfaceChart::barycentric(std::size_t t, double px, double py) const {
  const auto& a = plane_[triangles_[t][0]];
  const auto& b = plane_[triangles_[t][1]];
  const auto& c = plane_[triangles_[t][2]];
  const double d = cross2(b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
  const double l1 = cross2(px - a[0], py - a[1], c[0] - a[0], c[1] - a[1]) / d;
  const double l2 = cross2(b[0] - a[0], b[1] - a[1], px - a[0], py - a[1]) / d;
  return {1.0 - l1 - l2, l1, l2};
}

std::pair<std::size_t, double> SurfaceChart::nearest_border(double px, double py) const {
  std::size_t best = 0;
  double best_d2 = HUGE_VAL, best_t = 0.0;
  const std::size_t nb = border_plane_.size();
  for (std::size_t k = 0; k < nb; ++k) {
    const auto& p = border_plane_[k];
    const auto& q = border_plane_[(k + 1) % nb];
    const double ex = q[0] - p[0], ey = q[1] - p[1], len2 = ex * ex + ey * ey;
    const double t = len2 > 0 ? std::clamp(((px - p[0]) * ex + (py - p[1]) * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = p[0] + t * ex - px, dy = p[1] + t * ey - py, d2 = dx * dx + dy * dy;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
      best_t = t;
    }
  }
  return {best, best_t};
}

std::size_t SurfaceChart::locate(double px, double py, std::array<double, 3>& bary) const {
  const double cx = std::floor((px - lo_[0]) / cell_), cy = std::floor((py - lo_[1]) / cell_);
  if (cx >= 0 && cy >= 0 && cx < static_cast<double>(nx_) && cy < static_cast<double>(ny_)) {
    const std::size_t c = static_cast<std::size_t>(cy) * nx_ + static_cast<std::size_t>(cx);
    std::size_t best = triangles_.size();
    double best_min = -1e-12;
    for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::size_t t = cell_triangles_[k];
      const std::array<double, 3> b = barycentric(t, px, py);
      const double m = std::min({b[0], b[1], b[2]});
      if (m >= best_min) {
        best_min = m;
        best = t;
        bary = b;
      }
    }
    if (best < triangles_.size()) return best;
  }
  const std::size_t t = border_triangle_[nearest_border(px, py).first];
  bary = barycentric(t, px, py);
  return t;
}

Vec3 SurfaceChart::at(double px, double py) const {
  std::array<double, 3> b;
  const std::size_t t = locate(px, py, b);
  const geometry::Triangle& f = triangles_[t];
  return b[0] * points_[f[0]] + b[1] * points_[f[1]] + b[2] * points_[f[2]];
}

Vec3 SurfaceChart::normal_at(double px, double py) const {
  std::array<double, 3> b;
  return normals_[locate(px, py, b)];
}

double SurfaceChart::signed_distance(double px, double py) const {
  const auto [k, t] = nearest_border(px, py);
  const std::size_t nb = border_plane_.size();
  const auto& p = border_plane_[k];
  const auto& q = border_plane_[(k + 1) % nb];
  const double d = std::hypot(p[0] + t * (q[0] - p[0]) - px, p[1] + t * (q[1] - p[1]) - py);
  bool in = false;
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& a = border_plane_[i];
    const auto& b = border_plane_[(i + 1) % nb];
    if ((a[1] > py) != (b[1] > py) && px < a[0] + (py - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) in = !in;
  }
  return in ? -d : d;
}

std::vector<SurfaceChart::BorderCrossing> SurfaceChart::border_crossings(double x0, double y0, double x1,
                                                                         double y1) const {
  std::vector<BorderCrossing> out;
  const double dx = x1 - x0, dy = y1 - y0;
  const std::size_t nb = border_plane_.size();
  for (std::size_t k = 0; k < nb; ++k) {
    const auto& p = border_plane_[k];
    const auto& q = border_plane_[(k + 1) % nb];
    if (std::max(p[0], q[0]) < std::min(x0, x1) || std::min(p[0], q[0]) > std::max(x0, x1) ||
        std::max(p[1], q[1]) < std::min(y0, y1) || std::min(p[1], q[1]) > std::max(y0, y1))
      continue;
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double den = cross2(dx, dy, ex, ey);
    if (den == 0.0) continue;
    const double s = cross2(p[0] - x0, p[1] - y0, ex, ey) / den;
    const double t = cross2(p[0] - x0, p[1] - y0, dx, dy) / den;
    // The inside is on the left of each (counterclockwise) border edge.
    if (s > 0.0 && s < 1.0 && t >= 0.0 && t < 1.0) out.push_back({s, k, t, den < 0.0});
  }
  std::sort(out.begin(), out.end(), [](const BorderCrossing& a, const BorderCrossing& b) { return a.s < b.s; });
  return out;
}

}  // namespace crackmesh::cracks::detail
