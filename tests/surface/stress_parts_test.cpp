// The stress corpus (samples/make_stress_parts): thin walls, tiny edges, fillet chains,
// B-spline and periodic faces, poles and apexes, near-coincident faces, parts in metres and
// inches. Each meshes as the pipeline does at the bounding-box diagonal / 25: a sound
// boundary (closed, outward, no two triangles crossing), a validated volume mesh within the
// chord rule's reach of the CAD volume, its quality after improvement, and a surface no
// larger than its sizing rules explain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "crackmesh/geometry/quality.h"
#include "crackmesh/surface/cad.h"
#include "crackmesh/surface/surface.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "test_support.h"

namespace crackmesh {
namespace {

namespace fs = std::filesystem;

struct StressCase {
  const char* file;
  double alpha_min;      // after improvement, at least (below 0.1 where the CAD forces it)
  double volume_error;   // |mesh - CAD| / CAD, at most
  double surface_ratio;  // triangles over the plain size's count, at most (the rules' measured share, rounded up)
};

void PrintTo(const StressCase& c, std::ostream* os) { *os << c.file; }

class StressParts : public ::testing::TestWithParam<StressCase> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    ASSERT_EQ(
        std::system((std::string(CRACKMESH_MAKE_STRESS_PARTS) + " " + dir_->path().string() + " > /dev/null").c_str()),
        0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static test::TempDir* dir_;
};
test::TempDir* StressParts::dir_ = nullptr;

TEST_P(StressParts, MeshesSoundAtTheSizeAsked) {
  const StressCase& c = GetParam();
  const surface::CadModel model = surface::import_cad(dir_->path() / c.file);
  surface::TriangulationParams params;
  params.remesh = true;
  surface::TriangulationReport sizing;
  const geometry::SurfaceMesh surface = surface::triangulate(model, params, &sizing);
  const geometry::SurfaceCheck check = surface::check(surface);
  ASSERT_TRUE(check.ok()) << check.describe();
  EXPECT_EQ(sizing.triangles, surface.nb_triangles());
  EXPECT_LE(static_cast<double>(sizing.triangles), c.surface_ratio * sizing.plain_triangles);
  // Triangles no rule made finer are at least 3/4 of the target: no denser than (4/3)^2 of
  // the plain size's count over all the area.
  const auto at_size = sizing.by_rule.find("size");
  if (at_size != sizing.by_rule.end())
    EXPECT_LE(static_cast<double>(at_size->second), (16.0 / 9.0) * sizing.plain_triangles);

  geometry::TetMesh mesh = volume::generate(surface);
  volume::improve(mesh);
  const volume::ValidationReport report = volume::validate(mesh, surface);
  ASSERT_TRUE(report.ok()) << report.describe();
  const double volume = model.info().volume;
  double sum = 0.0;
  for (const auto& t : mesh.tets)
    sum += geometry::signed_volume(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
  EXPECT_LE(std::fabs(sum - volume), c.volume_error * volume);
  const geometry::QualityStats q = geometry::quality_stats(mesh);
  EXPECT_GE(q.alpha_min, c.alpha_min);
  std::printf("%s: %zu triangles (%.2fx plain), %lld tets, alpha min %.3f mean %.3f, volume %+.3f%%\n", c.file,
              surface.triangles.size(), sizing.triangles / sizing.plain_triangles, static_cast<long long>(q.tets),
              q.alpha_min, q.alpha_mean, 100.0 * (sum - volume) / volume);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, StressParts,
    // Measured (default angle 20 degrees): alpha min 0.22, 0.023 (the step
    // 1/100 of the size pins slivers on its sides), 0.39, 0.50, 0.40, 0.12,
    // 0.46, 0.000 (faces 1e-4 apart), 0.44, 0.39; volume off by 0, 0,
    // 0.09%, 0.46%, 0.62%, 0.47%, 1.07%, 0, 0.03%, 0.06%; surfaces 49x
    // (the floor sized to its 0.1), 1.1x, 6.1x (fillets of radius 2), 1.4x,
    // 1.2x, 1.5x, 3.1x, 1.4x, 1.6x, 1.5x the plain size's count; the knife (2.9 degrees)
    // alpha min 0.003 on its edge, its thin walls 15x.
    ::testing::Values(StressCase{"thin_floor.step", 0.1, 0.001, 60.0}, StressCase{"tiny_step.step", 0.02, 0.001, 2.0},
                      StressCase{"fillet_chain.step", 0.1, 0.005, 8.0}, StressCase{"loft.step", 0.1, 0.012, 3.0},
                      StressCase{"sphere.step", 0.1, 0.01, 2.0}, StressCase{"cone.step", 0.1, 0.008, 2.5},
                      StressCase{"torus.step", 0.1, 0.015, 5.0}, StressCase{"near_coincident.step", 0.0, 0.001, 2.0},
                      StressCase{"bracket_m.step", 0.1, 0.002, 2.5}, StressCase{"bracket_in.igs", 0.1, 0.002, 2.5},
                      StressCase{"knife.step", 0.001, 0.001, 18.0}),
    [](const ::testing::TestParamInfo<StressCase>& info) {
      std::string name = fs::path(info.param.file).stem().string();
      return name + (fs::path(info.param.file).extension() == ".igs" ? "_iges" : "");
    });

// The knife's two long faces meet at atan(1/20) = 2.86 degrees inside the solid: the
// triangulation names that pair of faces, and only it (the prism's other edges meet at 87 and
// 90 degrees), at a spot on the knife's line.
TEST_F(StressParts, KnifeEdgeIsNamedWithItsAngle) {
  const surface::CadModel model = surface::import_cad(dir_->path() / "knife.step");
  surface::TriangulationParams params;
  params.remesh = true;
  surface::TriangulationReport report;
  surface::triangulate(model, params, &report);
  ASSERT_EQ(report.sharp_edges.size(), 1u);
  const surface::SharpEdge& e = report.sharp_edges[0];
  EXPECT_NEAR(e.angle_deg, std::atan2(1.0, 20.0) * 180.0 / M_PI, 0.01);
  EXPECT_NEAR(e.at.x, 0.0, 1e-9);
  EXPECT_NEAR(e.at.y, 0.0, 1e-9);
  EXPECT_GT(e.at.z, 0.0);
  EXPECT_LT(e.at.z, 10.0);
  EXPECT_GE(e.edges, 10);  // the 10-long edge at the knife's size, 0.9
  EXPECT_LT(e.faces[0], e.faces[1]);
}

}  // namespace
}  // namespace crackmesh
