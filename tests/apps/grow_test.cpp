// crackmesh grow: a penny crack grown in its plane against the closed form, step by step,
// and the growth section's bad input.
#include "grow.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/validate.h"
#include "crackmesh/volume/zone.h"
#include "newman_raju.h"
#include "scenario.h"
#include "test_support.h"

using namespace crackmesh;
namespace fs = std::filesystem;

namespace {

// Steps grown in the test (the scenario asks for eight).
constexpr int STEPS = 8;

bool have_ccx() { return std::system("command -v ccx > /dev/null 2>&1") == 0; }

// A penny of radius 1 in a cube of side 20, uniform tension 100, grown 0.1 a step in its plane.
const char* PENNY =
    "model: {primitive: box, size: [20, 20, 20]}\n"
    "mesh: {size: 2.0}\n"
    "cracks:\n"
    "  - {name: penny, type: penny, center: [10, 10, 10], normal: [0, 0, 1], radius: 1.0, front_size: 0.1}\n"
    "analysis:\n"
    "  material: {E: 210000, nu: 0.3}\n"
    "  loads:\n"
    "    - {faces: [z_max], traction: [0, 0, 100]}\n"
    "    - {faces: [z_min], traction: [0, 0, -100]}\n"
    "growth:\n"
    "  steps: 8\n"
    "  da_max: 0.1\n"
    "  law: {paris: {C: 1.0e-12, m: 3.0}}\n"
    "  direction: plane\n"
    "outputs: [out/penny.msh]\n";

std::vector<long> read_map(const fs::path& file) {
  std::istringstream in(test::read_text(file));
  std::string line;
  std::getline(in, line);  // header
  std::vector<long> previous;
  while (std::getline(in, line)) previous.push_back(std::stol(line.substr(line.find(',') + 1)));
  return previous;
}

std::string load_error(const std::string& yaml) {
  test::TempDir dir;
  test::write_text(dir / "s.yaml", yaml);
  try {
    app::load_scenario(dir / "s.yaml");
  } catch (const geometry::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Grow, PennyInItsPlaneStaysACircleWithKAsTheClosedForm) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  test::TempDir dir;
  test::write_text(dir / "penny.yaml", PENNY);
  app::GrowOptions go;
  go.out_dir = dir / "growth";
  go.steps = STEPS;
  const app::GrowthResult r = app::run_growth(app::load_scenario(dir / "penny.yaml"), app::RunOptions{false, true}, go);
  ASSERT_FALSE(r.failed) << r.stop;
  EXPECT_EQ(r.stop, "steps");
  ASSERT_EQ(r.steps.size(), static_cast<std::size_t>(STEPS + 1));  // step 0 and those grown

  geometry::TetMesh before;
  for (const app::GrowthStep& st : r.steps) {
    SCOPED_TRACE("step " + std::to_string(st.step));
    ASSERT_EQ(st.cracks.size(), 1u);
    // The front: a circle about the axis, every radius within 1 % of the mean.
    double mean = 0.0;
    for (const app::GrowthPoint& p : st.cracks[0].points) mean += std::hypot(p.at.x - 10, p.at.y - 10);
    mean /= static_cast<double>(st.cracks[0].points.size());
    EXPECT_NEAR(mean, 1.0 + 0.1 * st.step, 0.01);
    for (const app::GrowthPoint& p : st.cracks[0].points) {
      EXPECT_NEAR(std::hypot(p.at.x - 10, p.at.y - 10) / mean, 1.0, 0.01);
      EXPECT_NEAR(p.at.z, 10.0, 1e-12);
    }
    // K_I = 2 sigma sqrt(a / pi), raised by the cube's finite size: 1.008 at a / L = 0.1
    // (as in the sif test), scaling with (a / L)^3.
    const double a_over_l = mean / 20.0;
    const double exact = 2.0 * 100.0 * std::sqrt(mean / M_PI) * (1.0 + 8.0 * std::pow(a_over_l, 3));
    for (const app::GrowthPoint& p : st.cracks[0].points) EXPECT_NEAR(p.k1 / exact, 1.0, 0.015);

    // The step's mesh, read back: valid, its crack open; its kept tets those of the step
    // before, in order, on the same points, bit for bit.
    const geometry::TetMesh mesh = geometry::read_volume(dir / ("growth/penny_step00" + std::to_string(st.step) + ".msh"));
    const geometry::CrackedSurface state = volume::crack_state(mesh);
    const volume::ValidationReport report = volume::validate(mesh, state);
    EXPECT_TRUE(report.ok()) << report.describe();
    EXPECT_EQ(mesh.nb_tets(), st.tets);
    if (st.step > 0) {
      const std::vector<long> previous =
          read_map(dir / ("growth/penny_step00" + std::to_string(st.step) + "_points.csv"));
      ASSERT_EQ(previous.size(), mesh.points.size());
      const std::int64_t kept = before.nb_tets() - st.zone_tets;
      EXPECT_GT(kept, 0);
      EXPECT_LT(st.zone_share, 0.5);
      std::size_t j = 0;
      for (std::int64_t t = 0; t < kept; ++t) {
        geometry::Tet old{};
        for (int i = 0; i < 4; ++i) {
          ASSERT_GE(previous[mesh.tets[t][i]], 0) << "kept tet " << t << " has a new point";
          old[i] = static_cast<geometry::Index>(previous[mesh.tets[t][i]]);
          ASSERT_EQ(mesh.points[mesh.tets[t][i]], before.points[old[i]]);
        }
        while (j < before.tets.size() && before.tets[j] != old) ++j;
        ASSERT_LT(j, before.tets.size()) << "kept tet " << t << " is not a tet of the step before (in order)";
        ++j;
      }
      EXPECT_GT(st.zone_quality.alpha_min, 0.1);
      EXPECT_GT(st.cycles, r.steps[st.step - 1].cycles);
    }
    before = mesh;
  }
  // The growth table: one row per front point and step, keys as documented.
  const nlohmann::json j = nlohmann::json::parse(test::read_text(r.json));
  EXPECT_EQ(j["stop"], "steps");
  ASSERT_EQ(j["steps"].size(), static_cast<std::size_t>(STEPS + 1));
  for (const char* key : {"step", "cycles", "tets", "zone_tets", "zone_share", "seconds", "cracks"})
    EXPECT_TRUE(j["steps"][1].contains(key)) << key;
  EXPECT_TRUE(j["steps"][1]["cracks"][0]["points"][0].contains("dK_eff"));
}

TEST(Grow, BadGrowthSectionsAreRefusedWithTheirPlace) {
  const std::string base =
      "model: {primitive: box, size: [10, 10, 10]}\n"
      "mesh: {size: 1.0}\n"
      "cracks:\n"
      "  - {name: penny, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1.0, front_size: 0.1}\n";
  const std::string analysis =
      "analysis:\n"
      "  material: {E: 210000, nu: 0.3}\n"
      "  loads: [{faces: [z_max], traction: [0, 0, 100]}]\n";
  auto growth = [](const std::string& da, const std::string& extra = "") {
    return "growth:\n  steps: 4\n  da_max: " + da + "\n  law: {paris: {C: 1.0e-12, m: 3.0}}\n" + extra;
  };
  const std::string out = "outputs: [out/p.msh]\n";
  // No analysis.
  std::string e = load_error(base + growth("0.2") + out);
  EXPECT_NE(e.find("s.yaml:6:3: growth: needs an analysis: section"), std::string::npos) << e;
  // da_max below a tenth of the front size, and above the crack's size.
  e = load_error(base + analysis + growth("0.005") + out);
  EXPECT_NE(e.find("s.yaml:10:11: growth.da_max: expected at least a tenth of crack penny's front_size 0.1"),
            std::string::npos)
      << e;
  e = load_error(base + analysis + growth("2") + out);
  EXPECT_NE(e.find("growth.da_max: expected at most crack penny's size 1, got 2"), std::string::npos) << e;
  // A direction, a ratio and a law that do not exist.
  e = load_error(base + analysis + growth("0.2", "  direction: sideways\n  load_ratio: 1\n") + out);
  EXPECT_NE(e.find("growth.direction: expected mts or plane"), std::string::npos) << e;
  EXPECT_NE(e.find("growth.load_ratio: expected a load ratio in [0, 1)"), std::string::npos) << e;
  e = load_error(base + analysis + "growth: {steps: 0, da_max: 0.2, law: {forman: {C: 1}}}\n" + out);
  EXPECT_NE(e.find("growth.steps: expected a whole number from 1 to 10000"), std::string::npos) << e;
  EXPECT_NE(e.find("growth.law.forman: unknown key"), std::string::npos) << e;
}

TEST(Grow, WithoutAGrowthSectionNothingIsWritten) {
  test::TempDir dir;
  test::write_text(dir / "p.yaml",
                   "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 1.0}\n"
                   "cracks:\n  - {name: p, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1, "
                   "front_size: 0.1}\noutputs: [out/p.msh]\n");
  const test::CommandResult r =
      test::run_command(std::string(CRACKMESH_BIN) + " grow " + (dir / "p.yaml").string() + " -o " +
                        (dir / "g").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no growth: section"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "g"));
}

namespace {

// A circle of new front points as a CSV (crack,x,y,z), about `h` apart.
std::string circle_csv(const std::string& crack, double r, double h, double z = 5.0) {
  std::string csv = "crack,x,y,z\n";
  const int n = static_cast<int>(std::ceil(2 * M_PI * r / h));
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * M_PI * i / n;
    csv += crack + "," + std::to_string(5 + r * std::cos(phi)) + "," + std::to_string(5 + r * std::sin(phi)) + "," +
           std::to_string(z) + "\n";
  }
  return csv;
}

}  // namespace

TEST(Remesh, ANewFrontFromAFileGrowsTheCrackOfAMeshFile) {
  test::TempDir dir;
  test::write_text(dir / "p.yaml",
                   "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 1.5}\n"
                   "cracks:\n  - {name: penny, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1, "
                   "front_size: 0.15}\noutputs: [p.msh]\n");
  app::run_scenario(app::load_scenario(dir / "p.yaml"), app::RunOptions{false, true});
  const geometry::TetMesh before = geometry::read_volume(dir / "p.msh");
  test::write_text(dir / "fronts.csv", circle_csv("penny", 1.3, 0.15));
  const std::string bin = CRACKMESH_BIN;
  const test::CommandResult r = test::run_command(bin + " remesh " + (dir / "p.msh").string() + " --fronts " +
                                                  (dir / "fronts.csv").string() + " -o " + (dir / "grown.msh").string() +
                                                  " --map " + (dir / "map.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const geometry::TetMesh after = geometry::read_volume(dir / "grown.msh");
  const geometry::CrackedSurface state = volume::crack_state(after);
  const volume::ValidationReport report = volume::validate(after, state);
  EXPECT_TRUE(report.ok()) << report.describe();
  ASSERT_EQ(state.fronts.size(), 1u);
  for (geometry::Index v : state.fronts[0].points)
    EXPECT_NEAR(std::hypot(after.points[v].x - 5, after.points[v].y - 5), 1.3, 1e-6);
  EXPECT_GT(after.nb_tets(), before.nb_tets() / 2);
  const std::vector<long> previous = read_map(dir / "map.csv");
  ASSERT_EQ(previous.size(), after.points.size());
  for (std::size_t v = 0; v < previous.size(); ++v)
    if (previous[v] >= 0) {
      ASSERT_EQ(after.points[v], before.points[previous[v]]);
    }

  // A crack the mesh lacks, a point that is not a number, and a front behind the old one:
  // an error naming the file (and row), and nothing written.
  for (const auto& [csv, expected] : std::vector<std::pair<std::string, std::string>>{
           {"crack,x,y,z\nellipse,1,2,3\n", "fronts.csv:2: the mesh has no crack \"ellipse\" (its cracks: penny)"},
           {"crack,x,y,z\npenny,1,abc,3\n", "fronts.csv:2: y: expected a number, got \"abc\""},
           {"crack,x\npenny,1\n", "fronts.csv:1: the header has no column \"y\""},
           {circle_csv("penny", 0.7, 0.15), "is not ahead of the old front"},
           {circle_csv("penny", 4.95, 0.15), "the new front reaches the body's surface at"}}) {
    test::write_text(dir / "fronts.csv", csv);
    const test::CommandResult bad = test::run_command(bin + " remesh " + (dir / "p.msh").string() + " --fronts " +
                                                      (dir / "fronts.csv").string() + " -o " +
                                                      (dir / "bad.msh").string());
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.output.find(expected), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir / "bad.msh"));
  }
}

TEST(Grow, InclinedPennyKinksByTheMtsAngleAndTurnsNormalToTheLoad) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  test::TempDir dir;
  // The penny's normal at 45 degrees to the load (z): mixed mode I and II along the front.
  test::write_text(dir / "incl.yaml",
                   "model: {primitive: box, size: [20, 20, 20]}\nmesh: {size: 2.0}\n"
                   "cracks:\n  - {name: penny, type: penny, center: [10, 10, 10], normal: [0, 1, 1], radius: 1.0, "
                   "front_size: 0.1}\n"
                   "analysis:\n  material: {E: 210000, nu: 0.3}\n  loads:\n"
                   "    - {faces: [z_max], traction: [0, 0, 100]}\n    - {faces: [z_min], traction: [0, 0, -100]}\n"
                   "growth: {steps: 6, da_max: 0.1, law: {paris: {C: 1.0e-12, m: 3.0}}, direction: mts}\n"
                   "outputs: [out/incl.msh]\n");
  app::GrowOptions go;
  go.out_dir = dir / "growth";
  const app::GrowthResult r = app::run_growth(app::load_scenario(dir / "incl.yaml"), app::RunOptions{false, true}, go);
  ASSERT_FALSE(r.failed) << r.stop;
  ASSERT_EQ(r.steps.size(), 7u);

  // Step 0: at the points of largest K_II, the kink the front took is the maximum
  // tangential stress criterion's for their K_II / K_I: 2 atan((1 - sqrt(1 + 8 r^2)) / 4 r).
  const auto& first = r.steps[0].cracks[0].points;
  std::vector<std::size_t> order(first.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::fabs(first[a].k2) > std::fabs(first[b].k2); });
  for (std::size_t j = 0; j < 4; ++j) {
    const app::GrowthPoint& p = first[order[j]];
    const double ratio = p.k2 / p.k1;
    const double mts = 2.0 * std::atan((1.0 - std::sqrt(1.0 + 8.0 * ratio * ratio)) / (4.0 * ratio));
    EXPECT_NEAR(p.kink * 180 / M_PI, mts * 180 / M_PI, 2.0) << "K_II / K_I = " << ratio;
    EXPECT_GT(std::fabs(mts) * 180 / M_PI, 45.0);  // a real kink: K_II / K_I about 1.2 there
  }
  // Where K_II was largest (the front's points in the plane x = 10, the load's plane), each
  // band grows closer to the plane normal to the load than the crack's 45 degrees, and the
  // last nearly in it; mode II has all but gone.
  for (std::size_t s = 1; s < r.steps.size(); ++s) {
    const auto& before = r.steps[s - 1].cracks[0].points;
    const auto& now = r.steps[s].cracks[0].points;
    for (int upper = 0; upper < 2; ++upper) {
      const app::GrowthPoint* q = nullptr;
      for (const app::GrowthPoint& p : now)
        if ((p.at.y > 10) == (upper == 1) && (!q || std::fabs(p.at.x - 10) < std::fabs(q->at.x - 10))) q = &p;
      ASSERT_NE(q, nullptr);
      const app::GrowthPoint* from = &before[0];
      for (const app::GrowthPoint& p : before)
        if (geometry::distance(p.at, q->at) < geometry::distance(from->at, q->at)) from = &p;
      const geometry::Vec3 d = q->at - from->at;
      const double slope = std::asin(std::fabs(d.z) / geometry::norm(d)) * 180 / M_PI;
      SCOPED_TRACE("step " + std::to_string(s) + (upper ? ", y > 10" : ", y < 10"));
      EXPECT_LT(slope, 30.0);
      if (s + 1 == r.steps.size()) {
        EXPECT_LT(slope, 10.0);
      }
    }
  }
  double mode_two = 0.0;
  for (const app::GrowthPoint& p : r.steps.back().cracks[0].points) mode_two += std::fabs(p.k2 / p.k1);
  EXPECT_LT(mode_two / static_cast<double>(r.steps.back().cracks[0].points.size()), 0.1);  // 0.75 at step 0
}

TEST(Grow, StopsWhenKEffReachesKc) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  test::TempDir dir;
  // K_I about 113 at the start: K_c = 50 stops the growth after the first solve. The
  // steps are written as the scenario asks: quadratic, with quarter points.
  test::write_text(dir / "kc.yaml",
                   "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 2.0, order: 2, quarter_point: true}\n"
                   "cracks:\n  - {name: penny, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1.0, "
                   "front_size: 0.2}\n"
                   "analysis:\n  material: {E: 210000, nu: 0.3}\n  loads:\n"
                   "    - {faces: [z_max], traction: [0, 0, 100]}\n    - {faces: [z_min], traction: [0, 0, -100]}\n"
                   "growth: {steps: 5, da_max: 0.2, law: {paris: {C: 1.0e-12, m: 3.0}}, K_c: 50}\n"
                   "outputs: [out/kc.msh]\n");
  app::GrowOptions go;
  go.out_dir = dir / "growth";
  const app::GrowthResult r = app::run_growth(app::load_scenario(dir / "kc.yaml"), app::RunOptions{false, true}, go);
  EXPECT_FALSE(r.failed) << r.stop;
  EXPECT_EQ(r.stop, "K_c");
  ASSERT_EQ(r.steps.size(), 1u);
  const geometry::TetMesh written = geometry::read_volume(dir / "growth/kc_step000.msh");
  EXPECT_TRUE(written.quadratic());
  EXPECT_EQ(written.nb_tets(), r.steps[0].tets);
  EXPECT_FALSE(fs::exists(dir / "growth/kc_step001.msh"));
  EXPECT_TRUE(fs::exists(r.report));
  const nlohmann::json j = nlohmann::json::parse(test::read_text(r.json));
  EXPECT_EQ(j["stop"], "K_c");
}

namespace {

// The two-point integration of Newman and Raju's K for a surface crack under constant
// amplitude (Paris exponent m): dc/da = (K_surface / K_deepest)^m, by Runge-Kutta in a
// from (a0, c0); returns c at a.
double newman_raju_c(double a0, double c0, double a, double t, double b, double m) {
  auto slope = [&](double x, double c) {
    return std::pow(test::newman_raju(x, c, t, b, 1.0, 0.0) / test::newman_raju(x, c, t, b, 1.0, M_PI / 2), m);
  };
  const int n = 400;
  const double h = (a - a0) / n;
  double x = a0, c = c0;
  for (int i = 0; i < n; ++i, x += h) {
    const double k1 = slope(x, c), k2 = slope(x + h / 2, c + h / 2 * k1), k3 = slope(x + h / 2, c + h / 2 * k2),
                 k4 = slope(x + h, c + h * k3);
    c += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return c;
}

// The depth a and half length c of the ellipse y^2 / c^2 + z^2 / a^2 = 1 fitted (least
// squares in 1 / c^2, 1 / a^2) to front points (y, z) about the crack's centre.
std::pair<double, double> fitted_ellipse(const std::vector<std::pair<double, double>>& yz) {
  double syy = 0, syz = 0, szz = 0, sy = 0, sz = 0;
  for (const auto& [y, z] : yz) {
    const double u = y * y, w = z * z;
    syy += u * u, syz += u * w, szz += w * w, sy += u, sz += w;
  }
  const double det = syy * szz - syz * syz;
  const double inv_c2 = (sy * szz - sz * syz) / det, inv_a2 = (syy * sz - syz * sy) / det;
  return {1.0 / std::sqrt(inv_a2), 1.0 / std::sqrt(inv_c2)};
}

}  // namespace

TEST(Grow, SurfaceCrackFollowsTheNewmanRajuIntegration) {
  if (!have_ccx()) GTEST_SKIP() << "CalculiX (ccx) is not installed";
  // The bundled sample: a = 2, c = 5 (a/c = 0.4) from the top face z = 10 of a plate 40
  // wide (b = 20), 10 thick, in the plane x = 20; tension 100, Paris m = 3, 0.5 a step.
  test::TempDir dir;
  const fs::path scenario = fs::path(CRACKMESH_SOURCE_DIR) / "samples/scenarios/semi_elliptical_growth.yaml";
  app::GrowOptions go;
  go.out_dir = dir / "growth";
  const app::GrowthResult r = app::run_growth(
      app::load_scenario(scenario, {"outputs=[" + (dir / "plate.msh").string() + "]"}), app::RunOptions{false, true}, go);
  ASSERT_FALSE(r.failed) << r.stop;
  ASSERT_EQ(r.steps.size(), 7u);
  const double t = 10, b = 20, m = 3;
  double a0 = 0, c0 = 0;
  for (const app::GrowthStep& st : r.steps) {
    SCOPED_TRACE("step " + std::to_string(st.step));
    ASSERT_EQ(st.cracks.size(), 1u);
    const auto& pts = st.cracks[0].points;
    ASSERT_FALSE(st.cracks[0].closed);
    // In its plane, its ends on the top face.
    for (const app::GrowthPoint& p : pts) EXPECT_NEAR(p.at.x, 20.0, 1e-9);
    EXPECT_EQ(pts.front().at.z, 10.0);
    EXPECT_EQ(pts.back().at.z, 10.0);
    std::vector<std::pair<double, double>> yz;
    for (const app::GrowthPoint& p : pts) yz.push_back({p.at.y - 20.0, 10.0 - p.at.z});
    const auto [a, c] = fitted_ellipse(yz);
    if (st.step == 0) a0 = a, c0 = c;
    // a/c against the two-point integration from where the crack started, at the same depth.
    const double reference = a / newman_raju_c(a0, c0, a, t, b, m);
    EXPECT_NEAR(a / c, reference, 0.05) << "a " << a << " c " << c;  // 0.027 at most measured
    // K at the deepest point as Newman and Raju give it.
    double deepest = 0.0;
    for (const app::GrowthPoint& p : pts) deepest = std::max(deepest, p.k1);
    EXPECT_NEAR(deepest / test::newman_raju(a, c, t, b, 100, M_PI / 2), 1.0, 0.05);  // 0.97-1.04 measured
    if (st.step > 0) EXPECT_GT(st.zone_quality.alpha_min, 0.1);
    // The step's mesh, read back, is valid with its crack open.
    const std::string name = "growth/plate_step00" + std::to_string(st.step) + ".msh";
    const geometry::TetMesh mesh = geometry::read_volume(dir / name);
    const volume::ValidationReport report = volume::validate(mesh, volume::crack_state(mesh));
    EXPECT_TRUE(report.ok()) << report.describe();
    if (st.step + 1 == static_cast<int>(r.steps.size())) EXPECT_NEAR(a / t, 0.5, 0.02);
  }
}

namespace {

// The mesh of `yaml` (written as dir/s.yaml, meshed to dir/m.msh), its one front moved by
// `move` (each point, ends included: the remesh puts them back on the surface), written as
// dir/f.csv; then `crackmesh remesh` to dir/g.msh. Returns the grown mesh, checked valid.
geometry::TetMesh grown_by(const test::TempDir& dir, const std::string& yaml,
                           const std::function<geometry::Vec3(const geometry::Vec3&)>& move, double front_size) {
  test::write_text(dir / "s.yaml", yaml);
  app::run_scenario(app::load_scenario(dir / "s.yaml"), app::RunOptions{false, true});
  const geometry::TetMesh before = geometry::read_volume(dir / "m.msh");
  const geometry::CrackedSurface state = volume::crack_state(before);
  EXPECT_EQ(state.fronts.size(), 1u);
  std::string csv = "crack,x,y,z\n";
  for (geometry::Index v : state.fronts.at(0).points) {
    const geometry::Vec3 q = move(before.points[v]);
    csv += state.crack_names[0] + "," + std::to_string(q.x) + "," + std::to_string(q.y) + "," + std::to_string(q.z) + "\n";
  }
  test::write_text(dir / "f.csv", csv);
  const test::CommandResult r =
      test::run_command(std::string(CRACKMESH_BIN) + " remesh " + (dir / "m.msh").string() + " --fronts " +
                        (dir / "f.csv").string() + " --front-size " + std::to_string(front_size) + " -o " +
                        (dir / "g.msh").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  geometry::TetMesh after = geometry::read_volume(dir / "g.msh");
  const volume::ValidationReport report = volume::validate(after, volume::crack_state(after));
  EXPECT_TRUE(report.ok()) << report.describe();
  EXPECT_NEAR(geometry::quality_stats(after).volume, geometry::quality_stats(before).volume,
              1e-9 * geometry::quality_stats(before).volume);
  return after;
}

}  // namespace

TEST(Remesh, ThroughCrackGrowsItsMouthsOnBothSideFaces) {
  // The CT specimen's through crack (front x = 25 from z = 0 to z = 25), moved 0.6 ahead:
  // both ends stay on the side faces, and each side face's mouth now reaches x = 25.6.
  test::TempDir dir;
  const std::string yaml =
      "model: {primitive: ct_specimen, width: 50, thickness: 25}\nmesh: {size: 4.0}\n"
      "cracks:\n  - {name: fatigue, type: through, start: [22.5, 0, 12.5], normal: [0, 1, 0], direction: [1, 0, 0],"
      " length: 2.5, front_size: 0.4}\noutputs: [m.msh]\n";
  const geometry::TetMesh after =
      grown_by(dir, yaml, [](const geometry::Vec3& p) { return p + geometry::Vec3{0.6, 0, 0}; }, 0.4);
  const geometry::CrackedSurface state = volume::crack_state(after);
  ASSERT_EQ(state.fronts.size(), 1u);
  const auto& f = state.fronts[0].points;
  for (geometry::Index v : f) EXPECT_NEAR(after.points[v].x, 25.6, 1e-6);
  EXPECT_EQ(std::min(after.points[f.front()].z, after.points[f.back()].z), 0.0);
  EXPECT_EQ(std::max(after.points[f.front()].z, after.points[f.back()].z), 25.0);
  // Every crack point on a side face (a mouth point) is twinned up to the new front's end.
  double reach[2] = {0, 0};
  for (std::size_t v = 0; v < after.points.size(); ++v) {
    const geometry::Vec3& p = after.points[v];
    if (state.twin[v] == geometry::NO_INDEX || (p.z != 0.0 && p.z != 25.0)) continue;
    EXPECT_EQ(p.y, 0.0);
    double& r = reach[p.z == 0.0 ? 0 : 1];
    r = std::max(r, p.x);
  }
  EXPECT_GT(reach[0], 25.6 - 0.5);
  EXPECT_GT(reach[1], 25.6 - 0.5);
}

TEST(Remesh, CornerCrackGrowsAlongBothFacesOfItsEdge) {
  // A quarter-elliptical corner crack at the edge x = 0, z = 10 of a box, in the plane
  // y = 5: a = 2 down the face x = 0, c = 3 along the top face; grown to a = 2.5, c = 3.5.
  test::TempDir dir;
  const std::string yaml =
      "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 2.0}\n"
      "cracks:\n  - {name: corner, type: quarter_ellipse, center: [0, 5, 10], normal: [0, 1, 0], axis_a: [0, 0, -1],"
      " axis_c: [1, 0, 0], a: 2, c: 3, front_size: 0.2}\noutputs: [m.msh]\n";
  const geometry::TetMesh after = grown_by(
      dir, yaml,
      [](const geometry::Vec3& p) {
        const double t = std::atan2((10.0 - p.z) / 2.0, p.x / 3.0);
        return geometry::Vec3{3.5 * std::cos(t), 5.0, 10.0 - 2.5 * std::sin(t)};
      },
      0.2);
  const geometry::CrackedSurface state = volume::crack_state(after);
  ASSERT_EQ(state.fronts.size(), 1u);
  const auto& f = state.fronts[0].points;
  const geometry::Vec3 &p = after.points[f.front()], &q = after.points[f.back()];
  // One end on the top face near x = 3.5, the other on the face x = 0 near z = 7.5.
  const geometry::Vec3& top = p.z == 10.0 ? p : q;
  const geometry::Vec3& side = p.z == 10.0 ? q : p;
  EXPECT_EQ(top.z, 10.0);
  EXPECT_NEAR(top.x, 3.5, 0.1);
  EXPECT_EQ(side.x, 0.0);
  EXPECT_NEAR(side.z, 7.5, 0.1);
  for (geometry::Index v : f) {
    const geometry::Vec3& a = after.points[v];
    EXPECT_NEAR(a.y, 5.0, 1e-9);
    EXPECT_NEAR(std::hypot(a.x / 3.5, (10.0 - a.z) / 2.5), 1.0, 0.02);
  }
}
