// Runs that must not take the machine: a size far too small is refused before any work,
// --max-tets caps the advancing front, and --time-limit, SIGINT and SIGTERM stop a run at
// its next check with the right exit status and no file left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "crackmesh/geometry/io.h"
#include "surfaces.h"
#include "test_support.h"

using namespace crackmesh;
using test::run_command;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string BIN = CRACKMESH_BIN;

// A cube of side 10 at mesh size `size`, written to dir/name.yaml, its mesh to dir/out.msh.
fs::path box_scenario(const TempDir& dir, const std::string& name, double size) {
  const fs::path file = dir / (name + ".yaml");
  test::write_text(file, "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: " + std::to_string(size) +
                             "}\noutputs: [out.msh]\n");
  return file;
}

// The files in `dir` other than the scenarios: what a stopped run left behind.
std::vector<std::string> left_behind(const TempDir& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().extension() != ".yaml") files.push_back(e.path().filename().string());
  return files;
}

}  // namespace

TEST(Limits, ASizeFarTooSmallIsRefusedBeforeAnyWork) {
  TempDir dir;
  // 0.001 on a cube of side 10: some 2.5e12 tets (it used to start triangulating for ever).
  const fs::path s = box_scenario(dir, "tiny", 0.001);
  const auto r = run_command("timeout 60 " + BIN + " run " + s.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("tiny.yaml:2:7: mesh.size: the mesh would have at least 2.5e+12 tets (volume 1000 at size "
                          "0.001), above --max-tets 50000000; raise the size or --max-tets"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(left_behind(dir).empty());
}

TEST(Limits, MaxTetsRefusesTheEstimateAndCapsTheFront) {
  TempDir dir;
  // Size 0.5: about 32k tets, estimated at 20k: refused at --max-tets 10000, made at 100000.
  const fs::path s = box_scenario(dir, "box", 0.5);
  auto r = run_command(BIN + " run " + s.string() + " -q --max-tets 10000");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("at least 2e+04 tets (volume 1000 at size 0.5), above --max-tets 10000"), std::string::npos)
      << r.output;
  EXPECT_TRUE(left_behind(dir).empty());
  r = run_command(BIN + " --max-tets 100000 run " + s.string() + " -q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out.msh"));
  // A surface mesh without --size gives no estimate: the front stops at the limit.
  geometry::write_surface(samples::box_surface({10, 10, 10}, 20, 20, 20), dir / "box.off");
  r = run_command(BIN + " volume " + (dir / "box.off").string() + " -o " + (dir / "again.msh").string() +
                  " --max-tets 5000 -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("the mesh passed the limit of 5000 tets (--max-tets)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "again.msh"));
}

TEST(Limits, TimeLimitAndSignalsStopCleanly) {
  TempDir dir;
  // Size 0.2: half a million tets, several seconds.
  const fs::path s = box_scenario(dir, "big", 0.2);
  auto r = run_command(BIN + " run " + s.string() + " --time-limit 0.5");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(": stopped at the time limit of 0.5 s (--time-limit)"), std::string::npos)
      << r.output;
  EXPECT_TRUE(left_behind(dir).empty());
  // SIGINT and SIGTERM a second in: 130 and 143, nothing written.
  for (const auto& [signal, status, text] : {std::tuple{"INT", 130, "interrupted by SIGINT"},
                                             std::tuple{"TERM", 143, "terminated by SIGTERM"}}) {
    r = run_command("timeout --preserve-status -s " + std::string(signal) + " 1 " + BIN + " run " + s.string());
    EXPECT_EQ(r.exit_code, status) << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << r.output;
    EXPECT_TRUE(left_behind(dir).empty());
  }
}

// Same scenario, same options: the same files, byte for byte, in every format (a cracked
// cube, its crack front refined, every stage run).
TEST(Determinism, SameScenarioTwiceWritesTheSameBytes) {
  const std::string scenario =
      "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 1.5}\n"
      "cracks:\n  - {name: p, type: penny, center: [5, 5, 5], normal: [0, 1, 1], radius: 1.5, front_size: 0.3}\n"
      "outputs: [m.msh, m.vtu, m.inp]\n";
  TempDir a, b;
  for (const TempDir* dir : {&a, &b}) {
    test::write_text(*dir / "s.yaml", scenario);
    const auto r = run_command(BIN + " run " + (*dir / "s.yaml").string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  for (const char* file : {"m.msh", "m.vtu", "m.inp"}) {
    const std::string first = test::read_text(a / file), second = test::read_text(b / file);
    EXPECT_GT(first.size(), 10000u) << file;
    EXPECT_TRUE(first == second) << file << " differs between two runs";
  }
}

// Two cracks listed the other way round: the same mesh, point for point and tet for tet
// (its numbering follows the scenario's order, as do the groups' ids), and each crack's
// faces and front the same under its name.
TEST(Determinism, CrackOrderChangesOnlyTheNumbering) {
  const std::string p = "  - {name: p, type: penny, center: [3, 5, 5], normal: [0, 1, 1], radius: 1.2, front_size: 0.3}\n";
  const std::string q = "  - {name: q, type: penny, center: [7, 5, 5], normal: [1, 0, 1], radius: 1.2, front_size: 0.3}\n";
  const std::string head = "model: {primitive: box, size: [10, 10, 10]}\nmesh: {size: 1.5}\ncracks:\n";
  TempDir a, b;
  test::write_text(a / "s.yaml", head + p + q + "outputs: [m.msh]\n");
  test::write_text(b / "s.yaml", head + q + p + "outputs: [m.msh]\n");
  for (const TempDir* dir : {&a, &b}) {
    const auto r = run_command(BIN + " run " + (*dir / "s.yaml").string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  using Corners = std::vector<std::array<double, 3>>;
  // The tets and each named group's boundary triangles by their corners' coordinates.
  const auto describe = [](const geometry::TetMesh& m) {
    const auto corners = [&](auto begin, auto end) {
      Corners c;
      for (auto it = begin; it != end; ++it) c.push_back({m.points[*it].x, m.points[*it].y, m.points[*it].z});
      std::sort(c.begin(), c.end());
      return c;
    };
    std::vector<Corners> tets;
    for (const geometry::Tet& t : m.tets) tets.push_back(corners(t.begin(), t.end()));
    std::sort(tets.begin(), tets.end());
    std::map<std::string, std::vector<Corners>> groups;
    for (std::size_t i = 0; i < m.boundary.size(); ++i)
      groups[m.patch_names.at(m.boundary_patch[i])].push_back(corners(m.boundary[i].begin(), m.boundary[i].end()));
    for (auto& [name, faces] : groups) std::sort(faces.begin(), faces.end());
    // The fronts in their order along the line.
    for (const geometry::PolyLine& line : m.lines) {
      Corners c;
      for (geometry::Index v : line.points) c.push_back({m.points[v].x, m.points[v].y, m.points[v].z});
      groups[line.name].push_back(c);
    }
    return std::pair{tets, groups};
  };
  const geometry::TetMesh ma = geometry::read_volume(a / "m.msh"), mb = geometry::read_volume(b / "m.msh");
  ASSERT_GT(ma.nb_tets(), 5000);
  EXPECT_EQ(ma.nb_points(), mb.nb_points());
  const auto [tets_a, groups_a] = describe(ma);
  const auto [tets_b, groups_b] = describe(mb);
  EXPECT_TRUE(tets_a == tets_b);
  EXPECT_TRUE(groups_a == groups_b);
  EXPECT_TRUE(groups_a.count("p_upper") && groups_a.count("q_lower") && groups_a.count("q_front"));
}
