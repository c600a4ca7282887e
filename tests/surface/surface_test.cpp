#include "crackmesh/surface/surface.h"

#include <gtest/gtest.h>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "structured_box.h"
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
