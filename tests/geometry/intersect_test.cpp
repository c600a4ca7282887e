#include "crackmesh/geometry/intersect.h"

#include <gtest/gtest.h>

#include <vector>

using namespace crackmesh::geometry;

namespace {
const Vec3 A{0, 0, 0}, B{1, 0, 0}, C{0, 1, 0};
}

TEST(SegmentTriangle, CrossingAndMissing) {
  EXPECT_TRUE(segment_triangle_intersect({0.2, 0.2, -1}, {0.2, 0.2, 1}, A, B, C));
  EXPECT_FALSE(segment_triangle_intersect({0.8, 0.8, -1}, {0.8, 0.8, 1}, A, B, C));
  EXPECT_FALSE(segment_triangle_intersect({0.2, 0.2, 0.1}, {0.2, 0.2, 1}, A, B, C));  // stops short
}

TEST(SegmentTriangle, TouchingCountsAsIntersecting) {
  EXPECT_TRUE(segment_triangle_intersect({0.2, 0.2, 0}, {0.2, 0.2, 1}, A, B, C));    // endpoint on the face
  EXPECT_TRUE(segment_triangle_intersect({0.5, 0.5, -1}, {0.5, 0.5, 1}, A, B, C));   // through an edge
  EXPECT_TRUE(segment_triangle_intersect({0, 0, -1}, {0, 0, 1}, A, B, C));           // through a vertex
  EXPECT_FALSE(segment_triangle_intersect({0.51, 0.5, -1}, {0.51, 0.5, 1}, A, B, C));
}

TEST(SegmentTriangle, Coplanar) {
  EXPECT_TRUE(segment_triangle_intersect({-1, 0.2, 0}, {2, 0.2, 0}, A, B, C));      // across
  EXPECT_TRUE(segment_triangle_intersect({0.1, 0.1, 0}, {0.2, 0.1, 0}, A, B, C));   // inside
  EXPECT_TRUE(segment_triangle_intersect({1, 0, 0}, {2, 0, 0}, A, B, C));           // touches a vertex
  EXPECT_FALSE(segment_triangle_intersect({1, 1, 0}, {2, 1, 0}, A, B, C));
  EXPECT_FALSE(segment_triangle_intersect({-1, -0.1, 0}, {2, -0.1, 0}, A, B, C));
}

TEST(TriangleTriangle, GeneralPosition) {
  EXPECT_TRUE(triangle_triangle_intersect(A, B, C, {0.2, 0.2, -1}, {0.2, 0.2, 1}, {0.2, 1.5, 0}));
  EXPECT_FALSE(triangle_triangle_intersect(A, B, C, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}));
  EXPECT_FALSE(triangle_triangle_intersect(A, B, C, {0.6, 0.6, -1}, {0.6, 0.6, 1}, {2, 2, 0}));
}

TEST(TriangleTriangle, CoplanarOverlapAndTouch) {
  EXPECT_TRUE(triangle_triangle_intersect(A, B, C, {0.1, 0.1, 0}, {0.2, 0.1, 0}, {0.1, 0.2, 0}));  // nested
  EXPECT_TRUE(triangle_triangle_intersect(A, B, C, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}));              // vertex touch
  EXPECT_FALSE(triangle_triangle_intersect(A, B, C, {1, 1, 0}, {2, 1, 0}, {1, 2, 0}));
}

class SharedIds : public ::testing::Test {
 protected:
  // 0..2: the base triangle in z = 0; others placed per test.
  std::vector<Vec3> P{A, B, C, {0.2, 0.2, 1}, {0.2, 0.2, -1}, {-1, -1, 0}, {1, 1, 0}, {0.3, -0.5, 0}, {-0.5, 0.3, 0}};
};

TEST_F(SharedIds, SharedEdgeNonCoplanarDoesNotCross) {
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {1, 0, 3}));
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {0, 1, 4}));
}

TEST_F(SharedIds, SharedEdgeCoplanarFoldOverlaps) {
  P.push_back({0.5, 0.3, 0});  // 9: same side of edge (0, 1) as vertex 2
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {1, 0, 9}));
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {1, 0, 7}));  // other side: a flat pair, fine
}

TEST_F(SharedIds, SharedVertex) {
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {0, 3, 5}));  // leaves the plane at once
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {0, 5, 7}));  // coplanar, outside the angle at 0
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {0, 6, 7}));   // coplanar, edge (0, 6) runs inside
  // Non-coplanar, but the far edge (3, 4) pierces the base triangle.
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {0, 3, 4}));
}

// Coplanar pairs around a shared vertex, as on a flat face: apart when one of the four edge
// lines through the vertex separates them (here only the other triangle's edge does),
// crossing when an edge of each runs along one ray.
TEST_F(SharedIds, SharedVertexCoplanarSectors) {
  P.push_back({-0.2, 1, 0});  // 9: at about 100 degrees
  P.push_back({0, -1, 0});    // 10: at 270 degrees
  P.push_back({2, 0, 0});     // 11: on the ray from 0 through 1, beyond 1
  P.push_back({1, -1, 0});    // 12
  EXPECT_FALSE(triangles_cross(P, {0, 1, 2}, {0, 9, 10}));   // the sectors 0-90 and 100-270 degrees
  EXPECT_FALSE(triangles_cross(P, {0, 9, 10}, {0, 1, 2}));
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {0, 11, 12}));   // edges (0, 1) and (0, 11) overlap
  EXPECT_TRUE(triangles_cross(P, {0, 11, 12}, {0, 1, 2}));
}

TEST_F(SharedIds, IdenticalTrianglesCross) { EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {2, 0, 1})); }

TEST_F(SharedIds, DisjointIdsUseTheClosedTest) {
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {3, 4, 6}));
  P.push_back({0, 0, 0});  // 9: coincides with point 0 but is another id
  P.push_back({0, -1, 1});
  P.push_back({0, -1, -1});
  EXPECT_TRUE(triangles_cross(P, {0, 1, 2}, {9, 10, 11}));  // touching at a point counts
}

TEST_F(SharedIds, SegmentFromSharedVertex) {
  EXPECT_FALSE(segment_crosses_triangle(P, 0, 1, {0, 1, 2}));  // an edge of the triangle
  EXPECT_FALSE(segment_crosses_triangle(P, 0, 3, {0, 1, 2}));  // leaves the plane
  EXPECT_TRUE(segment_crosses_triangle(P, 0, 6, {0, 1, 2}));   // runs inside, coplanar
  EXPECT_FALSE(segment_crosses_triangle(P, 0, 5, {0, 1, 2}));  // away from the triangle
  EXPECT_FALSE(segment_crosses_triangle(P, 7, 0, {0, 1, 2}));  // outside the angle at 0
  EXPECT_TRUE(segment_crosses_triangle(P, 3, 4, {0, 1, 2}));   // no shared id: pierces
}

TEST(LocateInTet, AllCases) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  EXPECT_EQ(locate_in_tet({0.1, 0.1, 0.1}, a, b, c, d), TetLocation::Interior);
  EXPECT_EQ(locate_in_tet({0.1, 0.1, 0.0}, a, b, c, d), TetLocation::OnFace);
  EXPECT_EQ(locate_in_tet({0.5, 0.0, 0.0}, a, b, c, d), TetLocation::OnEdge);
  EXPECT_EQ(locate_in_tet({0.0, 0.0, 1.0}, a, b, c, d), TetLocation::OnVertex);
  EXPECT_EQ(locate_in_tet({0.5, 0.5, 0.5}, a, b, c, d), TetLocation::Outside);
  EXPECT_EQ(locate_in_tet({-1e-300, 0.1, 0.1}, a, b, c, d), TetLocation::Outside);
}
