// crackmesh::geometry — exact geometric predicates.
//
// Every sign decision of the project goes through these. Each predicate evaluates a
// floating-point determinant with a forward error bound (a static filter); only when
// the sign is not certain does it fall back to an exact evaluation (CGAL's filtered
// kernel, inside predicates.cpp). The result is the exact sign of the determinant of
// the input doubles: no tolerance is involved.
#pragma once

#include <cmath>
#include <cstdint>

#include "crackmesh/geometry/vec3.h"

namespace crackmesh::geometry {

namespace detail {
int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);
}  // namespace detail

// Sign of det[b - a, c - a, d - a]: +1 when d lies on the side of plane (a, b, c) that
// its right-hand normal (b - a) x (c - a) points to, -1 on the other side, 0 when the
// four points are coplanar. orient3d(a, b, c, d) > 0 is a positively oriented tet.
inline int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  const double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  // det[a - d, b - d, c - d] = -det[b - a, c - a, d - a]
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  // Forward error bound of the expression above in IEEE double arithmetic: (7 + 56 eps) eps.
  constexpr double eps = 0x1p-53;
  constexpr double bound = (7.0 + 56.0 * eps) * eps;
  const double err = bound * permanent;
  if (det > err) return -1;
  if (-det > err) return 1;
  return detail::orient3d_exact(a, b, c, d);
}

// Sign of det[b - a, c - a] in the plane: +1 when (a, b, c) turn counter-clockwise.
inline int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double left = (ax - cx) * (by - cy);
  const double right = (ay - cy) * (bx - cx);
  const double det = left - right;
  constexpr double eps = 0x1p-53;
  constexpr double bound = (3.0 + 16.0 * eps) * eps;
  const double err = bound * (std::fabs(left) + std::fabs(right));
  if (det > err) return 1;
  if (-det > err) return -1;
  return detail::orient2d_exact(ax, ay, bx, by, cx, cy);
}

// How often each predicate needed its exact (multi-precision) path, for stage statistics;
// points on one axis-aligned plane (line) are decided without it and not counted.
struct PredicateStats {
  std::uint64_t orient3d_exact = 0;
  std::uint64_t orient2d_exact = 0;
};
PredicateStats predicate_stats();

}  // namespace crackmesh::geometry
