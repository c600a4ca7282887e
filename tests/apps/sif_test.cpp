// crackmesh sif: CalculiX on the quadratic quarter-point mesh, K by displacement correlation,
// against closed-form values.
#include "sif.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "scenario.h"
#include "newman_raju.h"
#include "test_support.h"

using namespace crackmesh;
namespace fs = std::filesystem;

namespace {

bool have_ccx() { return std::system("command -v ccx > /dev/null 2>&1") == 0; }

const char* PENNY =
    "model: {primitive: box, size: [10, 10, 10]}\n"
    "mesh: {size: 1.0}\n"
    "cracks:\n"
    "  - {name: penny, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1.0, front_size: 0.1}\n"
    "analysis:\n"
    "  material: {E: 210000, nu: 0.3}\n"
    "  loads:\n"
    "    - {faces: [z_max], traction: [0, 0, 100]}\n"
    "    - {faces: [z_min], traction: [0, 0, -100]}\n"
    "outputs: [out/penny.msh]\n";

}  // namespace

TEST(Sif, PennyCrackInACubeAgainstTheClosedForm) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  test::TempDir dir;
  test::write_text(dir / "penny.yaml", PENNY);
  app::SifOptions so;
  so.work_dir = dir / "job";
  const app::SifResult r = app::run_sif(app::load_scenario(dir / "penny.yaml"), app::RunOptions{false, true}, so);
  ASSERT_EQ(r.fronts.size(), 1u);
  // K_I = 2 sigma sqrt(a / pi) for a penny crack of radius a in an infinite body under
  // remote tension sigma; the cube of side 10 a raises it by about 0.8 %.
  const double exact = 2.0 * 100.0 * std::sqrt(1.0 / M_PI) * 1.008;
  double sum = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const app::FrontPointSif& p : r.fronts[0].points) {
    ASSERT_TRUE(std::isfinite(p.k1));
    const double ratio = p.k1 / exact;
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
    sum += ratio;
    EXPECT_LT(std::fabs(p.k2), 0.02 * exact);
    EXPECT_LT(std::fabs(p.k3), 0.02 * exact);
  }
  const double mean = sum / static_cast<double>(r.fronts[0].points.size());
  // Within 2 % at every front point and 1 % on average (measured 0.991 - 0.999, mean 0.995).
  EXPECT_GT(lo, 0.98);
  EXPECT_LT(hi, 1.02);
  EXPECT_NEAR(mean, 1.0, 0.01);
  // One CSV row and one JSON entry per front point.
  std::ifstream csv(r.csv);
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, r.fronts[0].points.size() + 1);
  const nlohmann::json j = nlohmann::json::parse(test::read_text(r.json));
  EXPECT_EQ(j["fronts"][0]["points"].size(), r.fronts[0].points.size());
  EXPECT_TRUE(fs::exists(dir / "out/penny.msh"));
}

TEST(Sif, RefusesWhatItCannotAnalyse) {
  test::TempDir dir;
  auto message = [&](const std::string& text, const std::string& ccx = "ccx") {
    test::write_text(dir / "s.yaml", text);
    app::SifOptions so;
    so.work_dir = dir / "job";
    so.ccx = ccx;
    try {
      app::run_sif(app::load_scenario(dir / "s.yaml"), app::RunOptions{false, true}, so);
    } catch (const geometry::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string f = (dir / "s.yaml").string();
  EXPECT_EQ(message("model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 0.5}\noutputs: [a.msh]\n"),
            f + ": no analysis: section (material and loads are needed for crackmesh sif)");
  EXPECT_EQ(message("model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 0.5}\n"
                    "analysis: {material: {E: 1, nu: 0.3}, loads: [{faces: [z_max], traction: [0, 0, 1]}]}\n"
                    "outputs: [a.msh]\n"),
            f + ": the scenario has no crack, so no front to compute stress-intensity factors along");
  EXPECT_EQ(message(PENNY, "no-such-ccx"),
            "CalculiX (no-such-ccx) is not installed or not on PATH: apt-get install calculix-ccx");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

using test::newman_raju;

TEST(Sif, SemiEllipticalSurfaceCrackAgainstNewmanRaju) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  // The bundled sample: a = 3, c = 5 in a plate 100 wide (b = 50), 10 thick, sigma = 100.
  test::TempDir dir;
  const fs::path scenario = fs::path(CRACKMESH_SOURCE_DIR) / "samples/scenarios/semi_elliptical_plate.yaml";
  app::SifOptions so;
  so.work_dir = dir / "job";
  const app::SifResult r = app::run_sif(app::load_scenario(scenario, {"outputs=[" + (dir / "plate.msh").string() + "]",
                                                                      "report=" + (dir / "plate.html").string()}),
                                        app::RunOptions{false, true}, so);
  ASSERT_EQ(r.fronts.size(), 1u);
  const auto& pts = r.fronts[0].points;
  // Each point's parametric angle: x = 50 + c cos(phi) along the surface, depth a sin(phi).
  auto phi_of = [](const geometry::Vec3& p) { return std::atan2((10.0 - p.z) / 3.0, std::fabs(p.y - 50.0) / 5.0); };
  const auto deepest = std::max_element(pts.begin(), pts.end(),
                                        [&](const auto& x, const auto& y) { return phi_of(x.at) < phi_of(y.at); });
  const double k_deep = newman_raju(3, 5, 10, 50, 100, M_PI / 2);
  EXPECT_NEAR(deepest->k1 / k_deep, 1.0, 0.05);  // 0.971 measured
  // At the free surface the front meets the surface's vertex singularity: within about a
  // front edge of it the point values read 5-7 % high, and sif extrapolates them from the
  // interior. The surface points against Newman-Raju at phi = 0, and the first point past
  // 5 degrees from each end (its own value) against Newman-Raju there.
  const double k_surface = newman_raju(3, 5, 10, 50, 100, 0.0);
  for (const auto& p : {pts.front(), pts.back()}) {
    EXPECT_TRUE(p.extrapolated);
    EXPECT_NEAR(p.k1 / k_surface, 1.0, 0.05);
    EXPECT_GT(p.raw_k1 / k_surface, 1.03);  // what the point itself gives
  }
  auto first_past = [&](auto begin, auto end) {
    for (auto it = begin; it != end; ++it)
      if (phi_of(it->at) >= 5.0 * M_PI / 180.0) return *it;
    return *begin;
  };
  for (const auto& p : {first_past(pts.begin(), pts.end()), first_past(pts.rbegin(), pts.rend())}) {
    const double phi = phi_of(p.at);
    EXPECT_LT(phi, 12.0 * M_PI / 180.0);
    EXPECT_FALSE(p.extrapolated);
    EXPECT_NEAR(p.k1 / newman_raju(3, 5, 10, 50, 100, phi), 1.0, 0.05);  // 1.000 measured at 7.6 degrees
  }
  // The report shows the curves.
  EXPECT_NE(test::read_text(dir / "plate.html").find("Stress-intensity factors"), std::string::npos);
}

TEST(Sif, FromAMeshFileAndTheGluedNegativeControl) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  test::TempDir dir;
  // The penny cube meshed linear by crackmesh run; sif reads it back, finds the crack by its
  // front line and face patches, makes it quadratic and solves.
  test::write_text(dir / "penny.yaml", PENNY);
  app::run_scenario(app::load_scenario(dir / "penny.yaml"), app::RunOptions{false, true});
  app::AnalysisSpec analysis;
  analysis.young = 210000;
  analysis.poisson = 0.3;
  analysis.loads = {{{"z_max"}, {0, 0, 100}, {}}, {{"z_min"}, {0, 0, -100}, {}}};
  app::SifOptions so;
  so.work_dir = dir / "job";
  const app::SifResult r = app::run_sif_on_mesh(dir / "out/penny.msh", analysis, so);
  ASSERT_EQ(r.fronts.size(), 1u);
  EXPECT_EQ(r.fronts[0].crack, "penny");
  const double exact = 2.0 * 100.0 * std::sqrt(1.0 / M_PI) * 1.008;
  for (const app::FrontPointSif& p : r.fronts[0].points) EXPECT_NEAR(p.k1 / exact, 1.0, 0.02);
  EXPECT_TRUE(fs::exists(dir / "job/penny_sif.csv"));

  // Negative control: the same mesh with the crack glued shut (each twin merged into its
  // original, the crack faces no longer boundary) has no open crack to analyse.
  geometry::TetMesh glued = geometry::read_volume(dir / "out/penny.msh");
  const geometry::CrackedSurface c = app::cracks_of_mesh(glued, "penny.msh");
  for (geometry::Tet& t : glued.tets)
    for (geometry::Index& v : t)
      if (c.point_side[v] < 0) v = c.twin[v];
  std::vector<geometry::Triangle> boundary;
  std::vector<geometry::Index> patch;
  for (std::size_t b = 0; b < glued.boundary.size(); ++b)
    if (c.side[b] == 0) {
      boundary.push_back(glued.boundary[b]);
      patch.push_back(glued.boundary_patch[b]);
    }
  glued.boundary = boundary;
  glued.boundary_patch = patch;
  geometry::write_volume(glued, dir / "glued.msh");
  try {
    app::run_sif_on_mesh(dir / "glued.msh", analysis, so);
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "glued.msh").string() + ": no open crack", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "job/glued.inp"));
}
