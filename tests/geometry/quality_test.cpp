#include "crackmesh/geometry/quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "structured_box.h"

using namespace crackmesh::geometry;

namespace {
// Regular tet of edge 1.
const Vec3 R0{0, 0, 0}, R1{1, 0, 0}, R2{0.5, std::sqrt(3.0) / 2, 0}, R3{0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)};
// The corner of the unit cube.
const Vec3 C0{0, 0, 0}, C1{1, 0, 0}, C2{0, 1, 0}, C3{0, 0, 1};
}  // namespace

TEST(TetQuality, RegularTet) {
  const TetQuality q = tet_quality(R0, R1, R2, R3);
  EXPECT_NEAR(q.volume, 1.0 / (6.0 * std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(q.alpha, 1.0, 1e-12);
  EXPECT_NEAR(q.gamma, 8.48528137423857, 1e-10);
  EXPECT_NEAR(q.gamma, GAMMA_REGULAR, 1e-12);
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / M_PI;  // 70.5288 degrees
  EXPECT_NEAR(q.min_dihedral, dihedral, 1e-9);
  EXPECT_NEAR(q.max_dihedral, dihedral, 1e-9);
  EXPECT_FALSE(q.is_zero_volume);
}

TEST(TetQuality, CubeCornerTet) {
  // Hand computation: V = 1/6; edges 1, 1, 1, sqrt2 x 3, so S_rms^2 = 1.5;
  // gamma = 1.5^1.5 * 6 = 11.0227; r_in = 3V / A with A = 1.5 + sqrt3 / 2,
  // r_circ = sqrt3 / 2, alpha = 3 r_in / r_circ = sqrt3 - 1; dihedrals 90 and 54.7356.
  const TetQuality q = tet_quality(C0, C1, C2, C3);
  EXPECT_DOUBLE_EQ(q.volume, 1.0 / 6.0);
  EXPECT_NEAR(q.gamma, std::pow(1.5, 1.5) * 6.0, 1e-12);
  EXPECT_NEAR(q.alpha, std::sqrt(3.0) - 1.0, 1e-12);
  EXPECT_NEAR(q.max_dihedral, 90.0, 1e-9);
  EXPECT_NEAR(q.min_dihedral, std::acos(1.0 / std::sqrt(3.0)) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(radius_ratio(C0, C1, C2, C3), q.alpha, 1e-15);
  EXPECT_NEAR(gamma_measure(C0, C1, C2, C3), q.gamma, 1e-12);
}

TEST(TetQuality, InvertedTetHasNegativeVolumeSameShape) {
  const TetQuality q = tet_quality(C0, C2, C1, C3);
  EXPECT_DOUBLE_EQ(q.volume, -1.0 / 6.0);
  EXPECT_NEAR(q.alpha, std::sqrt(3.0) - 1.0, 1e-12);
}

TEST(TetQuality, FlatTetIsZeroVolume) {
  const TetQuality q = tet_quality(C0, C1, C2, Vec3{0.3, 0.3, 0.0});
  EXPECT_TRUE(q.is_zero_volume);
  EXPECT_EQ(q.alpha, 0.0);
  EXPECT_TRUE(std::isinf(q.gamma));
}

TEST(TetQuality, SliverHasSmallAlphaAndLargeGamma) {
  // Four points near a square in a plane, lifted slightly: the classic sliver.
  const Vec3 a{0, 0, 0}, b{1, 0, 0.01}, c{1, 1, 0}, d{0, 1, 0.01};
  const TetQuality q = tet_quality(a, b, c, d);
  EXPECT_LT(std::fabs(q.alpha), 0.1);
  EXPECT_GT(q.gamma, 8.5 * 30);
  EXPECT_LT(q.min_dihedral, 5.0);
}

TEST(QualityStats, StructuredBox) {
  crackmesh::samples::BoxParams p;
  p.nx = p.ny = p.nz = 3;
  const TetMesh mesh = crackmesh::samples::structured_box(p);
  const QualityStats s = quality_stats(mesh);
  EXPECT_EQ(s.tets, 27 * 6);
  std::int64_t total = 0;
  for (auto c : s.alpha_histogram) total += c;
  EXPECT_EQ(total, s.tets);
  // Kuhn tets are all congruent: alpha = 3 r_in / r_circ of the path simplex.
  EXPECT_NEAR(s.alpha_min, s.alpha_max, 1e-12);
  EXPECT_NEAR(s.alpha_mean, 0.7174389352143, 1e-9);
  EXPECT_EQ(s.alpha_histogram[7], s.tets);
  EXPECT_NEAR(s.volume, 1.0, 1e-12);
  EXPECT_EQ(s.inverted, 0);
  EXPECT_NEAR(s.dihedral_min, 45.0, 1e-9);
  EXPECT_NEAR(s.dihedral_max, 90.0, 1e-9);
}

namespace {
// alpha = 6 det^2 / (S |N|) in the order of operations radius_ratio has always used (the
// front's choices depend on its exact value), written out on its own.
double reference_alpha(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 e1 = b - a, e2 = c - a, e3 = d - a;
  const double det = dot(e1, cross(e2, e3));
  const double s2_mean = (squared_norm(e1) + squared_norm(e2) + squared_norm(e3) + squared_distance(c, b) +
                          squared_distance(d, b) + squared_distance(d, c)) /
                         6.0;
  if (det * det <= 36e-24 * (s2_mean * s2_mean * s2_mean)) return 0.0;
  const Vec3 n1 = cross(e2, e3), n2 = cross(e3, e1), n3 = cross(e1, e2);
  const double s = norm(cross(c - b, d - b)) + norm(n1) + norm(n2) + norm(n3);
  const Vec3 numerator = squared_norm(e1) * n1 + squared_norm(e2) * n2 + squared_norm(e3) * n3;
  const double alpha = 6.0 * det * det / (s * norm(numerator));
  return std::isfinite(alpha) ? alpha : 0.0;
}
}  // namespace

// The ratio on a fixed base, radius_ratio and tet_quality's alpha are the reference value,
// bit for bit: random apexes of every scale, flat and degenerate ones too.
TEST(RadiusRatioOnBase, SameValueAsRadiusRatio) {
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;  // [-0.5, 0.5)
  };
  int compared = 0, zero = 0;
  for (int base = 0; base < 200; ++base) {
    const double scale = std::ldexp(1.0, static_cast<int>(next() * 60));
    const Vec3 a{next() * scale, next() * scale, next() * scale}, b{next() * scale, next() * scale, next() * scale},
        c{next() * scale, next() * scale, next() * scale};
    const RadiusRatioOnBase ratio(a, b, c);
    for (int k = 0; k < 50; ++k) {
      Vec3 d{next() * scale, next() * scale, next() * scale};
      if (k % 10 == 0) d = a + 0.25 * (b - a) + 0.5 * (c - a);  // in the base's plane
      if (k % 10 == 1) d = b;                                   // a base point
      const double expected = reference_alpha(a, b, c, d), got = ratio(d), single = radius_ratio(a, b, c, d),
                   quality = tet_quality(a, b, c, d).alpha;
      ASSERT_EQ(std::memcmp(&expected, &got, sizeof(double)), 0) << expected << " vs " << got;
      ASSERT_EQ(std::memcmp(&expected, &single, sizeof(double)), 0) << expected << " vs " << single;
      ASSERT_EQ(std::memcmp(&expected, &quality, sizeof(double)), 0) << expected << " vs " << quality;
      ++compared;
      zero += expected == 0.0;
    }
  }
  EXPECT_EQ(compared, 10000);
  EXPECT_GE(zero, 400);  // the flat apexes and the base points (and only a few others)
}
