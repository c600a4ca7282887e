#include "crackmesh/surface/surface.h"

#include <gtest/gtest.h>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "structured_box.h"
#include "surfaces.h"
#include "test_support.h"

using namespace crackmesh;

TEST(ReadClosedSurface, AcceptsAClosedBox) {
  test::TempDir d;
  samples::BoxParams p;
  const auto s = samples::boundary_surface(samples::structured_box(p));
  geometry::write_surface(s, d / "box.off");
  EXPECT_EQ(surface::read_closed_surface(d / "box.off").nb_triangles(), s.nb_triangles());
}

TEST(ReadClosedSurface, RejectsAnOpenSurfaceNamingTheEdge) {
  test::TempDir d;
  samples::BoxParams p;
  auto s = samples::boundary_surface(samples::structured_box(p));
  s.triangles.pop_back();
  s.patch.pop_back();
  geometry::write_surface(s, d / "open.obj");
  try {
    surface::read_closed_surface(d / "open.obj");
    FAIL() << "an open surface was accepted";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(e.code(), geometry::ErrorCode::InvalidMesh);
    const std::string m = e.what();
    EXPECT_NE(m.find("open.obj: not the closed boundary of a solid"), std::string::npos) << m;
    EXPECT_NE(m.find("open edge ("), std::string::npos) << m;
  }
}

TEST(SurfaceCheck, PassesAClosedSphereAndNamesCrossingTriangles) {
  const geometry::SurfaceMesh sphere = samples::sphere_surface({0, 0, 0}, 1.0, 2);
  EXPECT_TRUE(surface::check(sphere).ok()) << surface::check(sphere).describe();

  // Two closed boxes that overlap: each shell is fine, together they cross.
  geometry::SurfaceMesh s = samples::box_surface({1, 1, 1}, 3, 3, 3);
  const auto first = static_cast<geometry::Index>(s.triangles.size());
  geometry::SurfaceMesh moved = samples::box_surface({1, 1, 1}, 3, 3, 3);
  for (auto& p : moved.points) p += geometry::Vec3{0.5, 0.45, 0.4};
  samples::append(s, moved, 6);
  const geometry::SurfaceCheck c = surface::check(s);
  ASSERT_FALSE(c.ok());
  for (const auto& d : c.defects) {
    EXPECT_EQ(d.kind, geometry::SurfaceDefectKind::SelfIntersection);
    EXPECT_LT(d.triangle, first);
    EXPECT_GE(d.other, first);
  }
  const std::string m = c.describe(1);
  EXPECT_EQ(m.rfind("self-intersection: triangle ", 0), 0u) << m;
  EXPECT_NE(m.find(" crosses triangle "), std::string::npos) << m;

  // A shell alone is combinatorially checked first: an open one reports its open edge only.
  geometry::SurfaceMesh open = samples::box_surface({1, 1, 1}, 3, 3, 3);
  open.triangles.pop_back();
  if (!open.patch.empty()) open.patch.pop_back();
  const geometry::SurfaceCheck o = surface::check(open);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.defects.front().kind, geometry::SurfaceDefectKind::OpenEdge);
}
