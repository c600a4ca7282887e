#include "crackmesh/geometry/predicates.h"

#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cmath>
#include <random>

using namespace crackmesh::geometry;

namespace {

// Reference sign with exact rational arithmetic (CGAL's exact-constructions kernel).
int reference_orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  using FT = K::FT;
  const FT bx = FT(b.x) - FT(a.x), by = FT(b.y) - FT(a.y), bz = FT(b.z) - FT(a.z);
  const FT cx = FT(c.x) - FT(a.x), cy = FT(c.y) - FT(a.y), cz = FT(c.z) - FT(a.z);
  const FT dx = FT(d.x) - FT(a.x), dy = FT(d.y) - FT(a.y), dz = FT(d.z) - FT(a.z);
  const FT det = bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
  return CGAL::sign(det);
}

}  // namespace

TEST(Orient3d, SignOfTheUnitTet) {
  const Vec3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_EQ(orient3d(o, x, y, z), 1);
  EXPECT_EQ(orient3d(o, y, x, z), -1);
  EXPECT_EQ(orient3d(o, x, y, Vec3{0.3, 0.3, 0}), 0);
  EXPECT_EQ(orient3d(o, x, y, Vec3{5, -7, 0}), 0);
  EXPECT_EQ(orient3d(o, x, y, Vec3{0, 0, -1e-300}), -1);
}

TEST(Orient3d, ExactPathAgreesWithFilteredPath) {
  const Vec3 a{0.1, 0.2, 0.3}, b{1.7, -0.4, 2.2}, c{-0.9, 1.3, 0.5}, d{0.4, 0.4, -3.0};
  EXPECT_EQ(detail::orient3d_exact(a, b, c, d), orient3d(a, b, c, d));
  EXPECT_EQ(detail::orient3d_exact(b, a, c, d), orient3d(b, a, c, d));
}

TEST(Orient3d, NearlyCoplanarPointsMatchExactArithmetic) {
  // Points constructed on a plane in floating point are a hair off it, on either side;
  // the filter cannot decide and the exact path must give the true sign.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto before = predicate_stats().orient3d_exact;
  int mismatches = 0, zeros = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const double s = u(rng), t = u(rng);
    const Vec3 d = a + s * (b - a) + t * (c - a);
    const int o = orient3d(a, b, c, d);
    mismatches += (o != reference_orient3d(a, b, c, d));
    zeros += (o == 0);
    // Antisymmetry under a swap, also on the exact path.
    mismatches += (orient3d(b, a, c, d) != -o);
    mismatches += (orient3d(a, b, d, c) != -o);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(predicate_stats().orient3d_exact, before);  // the exact path did run
  EXPECT_LT(zeros, 2000);                                // and is not "always zero"
}

TEST(Orient3d, ExactlyCoplanarLargeCoordinates) {
  // Integers up to 2^40: every product is exact only in extended arithmetic.
  const double big = std::ldexp(1.0, 40);
  const Vec3 a{big, big + 1, 3}, b{big + 3, big + 5, 7}, c{big - 2, big + 9, -4};
  const Vec3 d = Vec3{2 * (b.x - a.x) - 3 * (c.x - a.x), 2 * (b.y - a.y) - 3 * (c.y - a.y),
                      2 * (b.z - a.z) - 3 * (c.z - a.z)} +
                 a;
  EXPECT_EQ(orient3d(a, b, c, d), 0);
  EXPECT_EQ(orient3d(a, b, c, d + Vec3{0, 0, 1}), reference_orient3d(a, b, c, d + Vec3{0, 0, 1}));
}

TEST(Orient2d, SignsAndCollinearity) {
  EXPECT_EQ(orient2d(0, 0, 1, 0, 0, 1), 1);
  EXPECT_EQ(orient2d(0, 0, 0, 1, 1, 0), -1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 3, 3), 0);
  // 0.1 * 3 is not 0.3 in binary: exact evaluation says the points are not collinear.
  EXPECT_NE(orient2d(0, 0, 0.1, 0.1, 0.3, 0.30000000000000004), 0);
  EXPECT_EQ(orient2d(0.5, 0.5, 12, 12, 24, 24), 0);
  EXPECT_EQ(detail::orient2d_exact(0, 0, 1, 0, 0, 1), 1);
}
