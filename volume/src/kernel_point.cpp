// A point that sees every face of a closed polyhedron from its inner side (a point of the
// polyhedron's kernel), for refilling cavities by joining their faces to it.
#include "kernel_point.h"

#include <algorithm>
#include <cmath>

#include "crackmesh/geometry/predicates.h"

namespace crackmesh::volume::detail {

using geometry::Index;
using geometry::Triangle;
using geometry::Vec3;

std::optional<Vec3> find_kernel_point(std::span<const Vec3> points, const std::vector<Triangle>& faces) {
  struct Plane {
    Vec3 n;
    double d;
  };
  std::vector<Plane> planes;
  Vec3 x{};
  double scale = 0.0;
  std::vector<Index> verts;
  for (const Triangle& f : faces) {
    const Vec3 a = points[f[0]], b = points[f[1]], c = points[f[2]];
    const Vec3 n = geometry::normalized(cross(b - a, c - a));
    planes.push_back({n, dot(n, a)});
    scale = std::max(scale, std::max({distance(a, b), distance(b, c), distance(c, a)}));
    verts.insert(verts.end(), f.begin(), f.end());
  }
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  for (Index v : verts) x += points[v];
  x = x / static_cast<double>(verts.size());
  double step = 0.2 * scale;
  Vec3 best = x;
  double best_margin = -HUGE_VAL;
  for (int it = 0; it < 300 && step > 1e-6 * scale; ++it) {
    std::size_t worst = 0;
    double margin = HUGE_VAL;
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const double m = dot(planes[k].n, x) - planes[k].d;
      if (m < margin) margin = m, worst = k;
    }
    if (margin > best_margin) {
      best_margin = margin;
      best = x;
    } else {
      step *= 0.7;
    }
    x = best + step * planes[worst].n;
  }
  for (const Triangle& f : faces)
    if (geometry::orient3d(points[f[0]], points[f[1]], points[f[2]], best) <= 0) return std::nullopt;
  return best;
}

}  // namespace crackmesh::volume::detail
