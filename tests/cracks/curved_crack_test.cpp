// Curved cracks from a file: a part-cylindrical crack surface embedded in a box meshes at
// every front size, body size and curvature of a sweep (the advancing front once stuck next
// to the crack's concave side, where the material is not on the inner side of every crack
// face around a point).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <ostream>
#include <string>

#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "surfaces.h"
#include "test_support.h"

using namespace crackmesh;

namespace {

struct Case {
  double radius;      // of the cylinder the crack lies on
  double front_size;  // at the crack front
  double size;        // the body's
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "radius " << c.radius << ", front size " << c.front_size << ", size " << c.size;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  auto text = [](double v) { return std::to_string(static_cast<int>(std::lround(v * 10000))); };
  return "r" + text(info.param.radius) + "_h" + text(info.param.front_size) + "_s" + text(info.param.size);
}

// A 60-degree arc of a cylinder of radius r about an axis parallel to z, 4 high, its middle
// at the centre of the box [0, 20]^3, as an OBJ grid.
void write_cylinder_crack(const std::filesystem::path& file, double r) {
  std::ofstream out(file);
  const int nt = 30, nh = 10;
  for (int j = 0; j <= nh; ++j)
    for (int i = 0; i <= nt; ++i) {
      const double th = (-30.0 + 60.0 * i / nt) * M_PI / 180.0, h = -2.0 + 4.0 * j / nh;
      out << "v " << 10 - r + r * std::cos(th) << ' ' << 10 + r * std::sin(th) << ' ' << 10 + h << '\n';
    }
  auto id = [&](int i, int j) { return j * (nt + 1) + i + 1; };
  for (int j = 0; j < nh; ++j)
    for (int i = 0; i < nt; ++i) {
      out << "f " << id(i, j) << ' ' << id(i + 1, j) << ' ' << id(i + 1, j + 1) << '\n';
      out << "f " << id(i, j) << ' ' << id(i + 1, j + 1) << ' ' << id(i, j + 1) << '\n';
    }
}

class CurvedCrack : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(CurvedCrack, MeshesOpensAndValidates) {
  const Case c = GetParam();
  test::TempDir dir;
  write_cylinder_crack(dir / "cyl.obj", c.radius);
  const int cells = static_cast<int>(std::ceil(20.0 / c.size));
  const geometry::SurfaceMesh box = samples::box_surface({20, 20, 20}, cells, cells, cells);
  const cracks::CrackSpec spec{"cyl", cracks::SurfaceCrack{(dir / "cyl.obj").string()}, c.front_size};
  const geometry::CrackedSurface cs = cracks::insert(box, {spec}, {0.3, c.size});
  geometry::TetMesh mesh = volume::generate(cs);
  volume::ImproveParams ip;
  ip.point_side = cs.point_side;
  volume::improve(mesh, ip);
  const volume::ValidationReport report = volume::validate(mesh, cs);
  EXPECT_TRUE(report.ok()) << report.describe();
  EXPECT_EQ(report.two_sided_tets, 0);
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 8000.0, 1e-8);
  EXPECT_GT(geometry::quality_stats(mesh).alpha_min, 0.1);
}

// Radius 8 with front size 0.0925 stuck at every body size before the side test learnt
// concave crack sides; the sweep adds the other sizes and curvatures around it.
INSTANTIATE_TEST_SUITE_P(Sweep, CurvedCrack, ::testing::ValuesIn([] {
                           std::vector<Case> cases;
                           for (double r : {4.0, 8.0, 16.0})
                             for (double h : {0.0925, 0.13, 0.2, 0.3})
                               for (double s : {1.0, 1.5, 2.0}) cases.push_back({r, h, s});
                           return cases;
                         }()),
                         case_name);
