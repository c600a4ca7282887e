#include "crackmesh/geometry/surface_check.h"

#include <gtest/gtest.h>

#include "structured_box.h"

using namespace crackmesh::geometry;

namespace {
SurfaceMesh box_surface() {
  crackmesh::samples::BoxParams p;
  p.nx = p.ny = p.nz = 2;
  return crackmesh::samples::boundary_surface(crackmesh::samples::structured_box(p));
}
}  // namespace

TEST(SurfaceCheck, ClosedBoxIsValid) {
  const SurfaceMesh s = box_surface();
  const SurfaceCheck c = check_closed_surface(s);
  EXPECT_TRUE(c.ok()) << c.describe();
  EXPECT_NEAR(c.enclosed_volume, 1.0, 1e-12);
}

TEST(SurfaceCheck, MissingTriangleGivesOpenEdges) {
  SurfaceMesh s = box_surface();
  s.triangles.erase(s.triangles.begin() + 5);
  const SurfaceCheck c = check_closed_surface(s);
  ASSERT_EQ(c.defects.size(), 3u);
  for (const auto& d : c.defects) EXPECT_EQ(d.kind, SurfaceDefectKind::OpenEdge);
  EXPECT_NE(c.describe().find("open edge ("), std::string::npos);
}

TEST(SurfaceCheck, FlippedTriangleIsInconsistent) {
  SurfaceMesh s = box_surface();
  std::swap(s.triangles[7][1], s.triangles[7][2]);
  const SurfaceCheck c = check_closed_surface(s);
  ASSERT_EQ(c.defects.size(), 3u);
  for (const auto& d : c.defects) {
    EXPECT_EQ(d.kind, SurfaceDefectKind::InconsistentOrientation);
    EXPECT_TRUE(d.triangle == 7 || d.other == 7);
  }
}

TEST(SurfaceCheck, AllFlippedIsInward) {
  SurfaceMesh s = box_surface();
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  const SurfaceCheck c = check_closed_surface(s);
  ASSERT_EQ(c.defects.size(), 1u);
  EXPECT_EQ(c.defects[0].kind, SurfaceDefectKind::InwardOrientation);
  EXPECT_NEAR(c.enclosed_volume, -1.0, 1e-12);
}

TEST(SurfaceCheck, DegenerateDuplicateAndNonManifold) {
  SurfaceMesh s = box_surface();
  const Index n = s.nb_points();
  s.points.push_back((s.points[s.triangles[0][0]] + s.points[s.triangles[0][1]]) / 2.0);  // on an edge
  s.triangles.push_back({s.triangles[0][0], s.triangles[0][1], n});  // collinear
  s.triangles.push_back(s.triangles[3]);                             // duplicate
  const SurfaceCheck c = check_closed_surface(s);
  ASSERT_GE(c.defects.size(), 2u);
  EXPECT_EQ(c.defects[0].kind, SurfaceDefectKind::DegenerateTriangle);
  EXPECT_EQ(c.defects[0].triangle, s.nb_triangles() - 2);
  EXPECT_EQ(c.defects[1].kind, SurfaceDefectKind::DuplicateTriangle);
  EXPECT_EQ(c.defects[1].other, 3);

  SurfaceMesh t = box_surface();
  t.points.push_back({0.5, 0.5, 0.5});
  const Triangle f = t.triangles[0];
  t.triangles.push_back({f[1], f[0], t.nb_points() - 1});  // a third triangle on edge (f0, f1)
  const SurfaceCheck c2 = check_closed_surface(t);
  bool found = false;
  for (const auto& d : c2.defects) found |= d.kind == SurfaceDefectKind::NonManifoldEdge;
  EXPECT_TRUE(found) << c2.describe();
}

TEST(SurfaceCheck, NonFiniteAndOutOfRange) {
  SurfaceMesh s = box_surface();
  s.points[0].x = std::nan("");
  EXPECT_EQ(check_closed_surface(s).defects.at(0).kind, SurfaceDefectKind::NonFinitePoint);
  s = box_surface();
  s.triangles[2][1] = s.nb_points();
  EXPECT_EQ(check_closed_surface(s).defects.at(0).kind, SurfaceDefectKind::PointOutOfRange);
}
