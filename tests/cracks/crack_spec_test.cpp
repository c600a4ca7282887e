#include "crackmesh/cracks/crack_spec.h"

#include <gtest/gtest.h>

using namespace crackmesh::cracks;

TEST(CrackSpec, ValidPenny) {
  const CrackSpec s{"penny1", PennyCrack{{5, 5, 5}, {0, 0, 1}, 1.0}, 0.05};
  EXPECT_TRUE(check(s).empty());
  EXPECT_STREQ(type_name(s.shape), "penny");
}

TEST(CrackSpec, ProblemsNameTheCrackAndField) {
  const CrackSpec s{"e1", EllipticalCrack{{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, -1.0, 2.0}, 0.0};
  const auto p = check(s);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], "crack e1: major_axis must not be parallel to normal");
  EXPECT_EQ(p[1], "crack e1: a must be a positive number");
  EXPECT_EQ(p[2], "crack e1: front_size must be a positive number");
}

TEST(CrackSpec, ZeroNormalAndNaN) {
  const CrackSpec s{"t", ThroughCrack{{0, std::nan(""), 0}, {0, 0, 0}, {1, 0, 0}, 3.0}, 0.1};
  const auto p = check(s);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "crack t: start must have finite coordinates");
  EXPECT_EQ(p[1], "crack t: normal must be a non-zero vector");
}
