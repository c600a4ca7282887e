// The crackmesh command: exit codes, messages, JSON output, no partial files, and
// agreement of `crackmesh quality` with the independent checker shared/tools/meshcheck.py.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "structured_box.h"
#include "test_support.h"

using namespace crackmesh;
using test::run_command;
using test::TempDir;

namespace {

const std::string BIN = CRACKMESH_BIN;

geometry::TetMesh box_with_slivers() {
  samples::BoxParams p;
  p.nx = 4;
  p.ny = 3;
  p.nz = 3;
  p.jitter = 0.14;
  geometry::TetMesh m = samples::structured_box(p);
  // Append bad elements so every statistic is exercised: a sliver, a needle, an inverted tet.
  const geometry::Index n = m.nb_points();
  m.points.insert(
      m.points.end(),
      {{0, 0, 2}, {1, 0, 2.01}, {1, 1, 2}, {0, 1, 2.01}, {0.5, 0.5, 2.3}, {0.5, 0.5, 4}, {0.02, 0, 2}, {0, 0.02, 2}});
  m.tets.push_back({n, n + 1, n + 2, n + 3});
  m.tets.push_back({n, n + 6, n + 7, n + 5});
  m.tets.push_back({n, n + 2, n + 1, n + 4});
  m.region.insert(m.region.end(), {0, 0, 0});
  return m;
}

}  // namespace

TEST(Cli, HelpAndVersion) {
  auto r = run_command(BIN + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("quality"), std::string::npos);
  r = run_command(BIN + " --version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("crackmesh 0."), std::string::npos) << r.output;
  for (const char* sub : {"quality", "convert", "validate"}) {
    r = run_command(BIN + " " + sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
  }
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_command(BIN).exit_code, 2);
  EXPECT_EQ(run_command(BIN + " frobnicate").exit_code, 2);
  EXPECT_EQ(run_command(BIN + " quality").exit_code, 2);
  EXPECT_EQ(run_command(BIN + " quality --bogus x.msh").exit_code, 2);
}

TEST(Cli, BadFilesExitWithOneAndAMessage) {
  TempDir d;
  auto r = run_command(BIN + " quality " + (d / "missing.msh").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.msh: no such file"), std::string::npos) << r.output;
  test::write_text(d / "bad.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 x\n");
  r = run_command(BIN + " quality " + (d / "bad.msh").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.msh:5: expected an integer for the node count, got \"x\""), std::string::npos)
      << r.output;
}

TEST(Cli, QualityJsonMatchesTheLibrary) {
  TempDir d;
  const auto m = box_with_slivers();
  geometry::write_volume(m, d / "m.msh");
  const auto r = run_command(BIN + " quality --json " + (d / "m.msh").string() + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const auto s = geometry::quality_stats(m);
  EXPECT_EQ(j["tets"], s.tets);
  EXPECT_EQ(j["alpha"]["mean"].get<double>(), s.alpha_mean);
  EXPECT_EQ(j["alpha"]["min"].get<double>(), s.alpha_min);
  EXPECT_EQ(j["alpha"]["max"].get<double>(), s.alpha_max);
  EXPECT_EQ(j["alpha"]["count_below_0.1"], s.alpha_below_01);
  EXPECT_GE(s.alpha_below_01, 2);  // the sliver and the needle
  EXPECT_EQ(j["inverted"], 1);
  EXPECT_EQ(j["dihedral"]["min"].get<double>(), s.dihedral_min);
  EXPECT_EQ(j["gamma"]["max"].get<double>(), s.gamma_max);
}

TEST(Cli, QualityAgreesWithMeshcheck) {
  const std::string checker = std::string(CRACKMESH_SHARED_DIR) + "/tools/meshcheck.py";
  if (!std::filesystem::exists(checker)) GTEST_SKIP() << "no " << checker;
  if (!test::has_python_module("numpy") || !test::has_python_module("meshio")) GTEST_SKIP() << "no numpy/meshio";
  TempDir d;
  const auto m = box_with_slivers();
  for (const std::string ext : {".msh", ".vtu", ".mesh"}) {
    const auto path = (d / ("m" + ext)).string();
    geometry::write_volume(m, path);
    const auto ours = run_command(BIN + " quality --json " + path + " 2>/dev/null");
    const auto theirs = run_command("/usr/bin/python3 " + checker + " " + path + " --no-topology 2>/dev/null");
    ASSERT_EQ(ours.exit_code, 0) << ours.output;
    ASSERT_EQ(theirs.exit_code, 0) << theirs.output;
    const auto a = nlohmann::json::parse(ours.output);
    const auto b = nlohmann::json::parse(theirs.output);
    EXPECT_EQ(a["tets"], b["tets"]) << ext;
    const double tol = 1e-6;
    EXPECT_NEAR(a["alpha"]["mean"], b["alpha_mean"], tol) << ext;
    EXPECT_NEAR(a["alpha"]["min"], b["alpha_min"], tol) << ext;
    EXPECT_NEAR(a["alpha"]["below_0.1"], b["alpha_lt_0.1"], tol) << ext;
    EXPECT_NEAR(a["alpha"]["below_0.2"], b["alpha_lt_0.2"], tol) << ext;
    EXPECT_NEAR(a["dihedral"]["min"], b["dihedral_min_deg"], tol) << ext;
    EXPECT_NEAR(a["dihedral"]["max"], b["dihedral_max_deg"], tol) << ext;
    EXPECT_NEAR(a["gamma"]["mean"], b["gamma_mean"], tol * b["gamma_mean"].get<double>()) << ext;
    EXPECT_NEAR(a["gamma"]["max"], b["gamma_max"], tol * b["gamma_max"].get<double>()) << ext;
  }
}

TEST(Cli, ConvertWritesNothingOnFailure) {
  TempDir d;
  auto m = samples::structured_box({});
  std::swap(m.tets[0][0], m.tets[0][1]);  // inverted: not a valid mesh
  geometry::write_volume(m, d / "inverted.mesh");
  auto r = run_command(BIN + " convert " + (d / "inverted.mesh").string() + " " + (d / "out.msh").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("tet 0 ("), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d / "out.msh"));
  r = run_command(BIN + " convert " + (d / "inverted.mesh").string() + " " + (d / "no" / "out.msh").string());
  EXPECT_EQ(r.exit_code, 1);
}

TEST(Cli, ConvertAndValidate) {
  TempDir d;
  geometry::write_volume(samples::structured_box({}), d / "box.mesh");
  auto r = run_command(BIN + " convert " + (d / "box.mesh").string() + " " + (d / "box.inp").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(BIN + " validate " + (d / "box.inp").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos);
  // A surface .mesh converts to a surface format.
  geometry::write_surface(samples::boundary_surface(samples::structured_box({})), d / "s.mesh");
  r = run_command(BIN + " convert " + (d / "s.mesh").string() + " " + (d / "s.stl").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(geometry::read_surface(d / "s.stl").nb_triangles(), 6 * 4 * 4 * 2);
}

TEST(Cli, VolumeMeshesValidatesAndWrites) {
  TempDir d;
  const std::string surf = (d / "box.off").string(), out = (d / "box.msh").string();
  ASSERT_EQ(run_command(std::string(CRACKMESH_MAKE_SURFACE) + " box " + surf + " 4").exit_code, 0);
  const auto r = run_command(BIN + " volume " + surf + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("validated: exact boundary conformity"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("improved"), std::string::npos) << r.output;
  const auto mesh = geometry::read_volume(out);
  EXPECT_EQ(geometry::quality_stats(mesh).alpha_below_01, 0);
  EXPECT_EQ(run_command(BIN + " validate " + out + " --surface " + surf).exit_code, 0);
  // improve on an existing mesh keeps it valid
  const auto i = run_command(BIN + " improve " + out + " -o " + (d / "again.vtu").string());
  EXPECT_EQ(i.exit_code, 0) << i.output;
}

// A CAD model goes straight to `crackmesh volume` (triangulated and remeshed first), and
// `crackmesh surface` takes the size bounds and the curvature ratio.
TEST(Cli, VolumeAndSurfaceTakeCadModels) {
  TempDir d;
  const std::string hub = std::string(CRACKMESH_SOURCE_DIR) + "/samples/parts/hub.step";
  const auto r = run_command(BIN + " volume " + hub + " -o " + (d / "hub.msh").string() + " --size 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto mesh = geometry::read_volume(d / "hub.msh");
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 40961.33653, 0.01 * 40961.33653);
  std::set<std::string> names;
  for (const auto& [id, name] : mesh.patch_names) names.insert(name);
  EXPECT_EQ(names.size(), 15u);  // one per CAD face
  const auto s = run_command(BIN + " surface " + hub + " -o " + (d / "hub.off").string() +
                             " --remesh --size 4 --min-size 2 --max-size 5 --curvature 0.05");
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_EQ(run_command(BIN + " surface " + hub + " -o x.off --min-size -1").exit_code, 2);
}

TEST(Cli, VolumeRefusesABadSurfaceAndWritesNothing) {
  TempDir d;
  test::write_text(d / "open.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n");
  auto r = run_command(BIN + " volume " + (d / "open.off").string() + " -o " + (d / "x.msh").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("open.off: the boundary cannot be meshed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("open edge ("), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d / "x.msh"));
  EXPECT_EQ(run_command(BIN + " volume " + (d / "open.off").string() + " -o x.stl").exit_code, 1);
  EXPECT_EQ(run_command(BIN + " volume " + (d / "open.off").string() + " -o x.msh --size -1").exit_code, 2);
}

// `crackmesh run --quarter-point` writes quadratic tets with quarter points at the front;
// `crackmesh sif` refuses a mesh input without a material, naming the option.
TEST(Cli, RunQuarterPointAndSifOptions) {
  TempDir d;
  test::write_text(d / "s.yaml",
                   "model: {primitive: box, size: [4, 4, 4]}\nmesh: {size: 1}\n"
                   "cracks:\n  - {name: p, type: penny, center: [2, 2, 2], normal: [0, 0, 1], radius: 0.6, "
                   "front_size: 0.1}\noutputs: [q.inp]\n");
  const auto r = run_command(BIN + " run " + (d / "s.yaml").string() + " --quarter-point -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const geometry::TetMesh m = geometry::read_volume(d / "q.inp");
  EXPECT_TRUE(m.quadratic());
  EXPECT_NE(test::read_text(d / "q.inp").find("*ELSET, ELSET=p_front_elements"), std::string::npos);
  const auto bad = run_command(BIN + " run " + (d / "s.yaml").string() + " --quarter-point --order 1 -q");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("--quarter-point needs quadratic tets"), std::string::npos) << bad.output;
  const auto sif = run_command(BIN + " sif " + (d / "q.inp").string() + " --load z_max=0,0,1");
  EXPECT_EQ(sif.exit_code, 1);
  EXPECT_NE(sif.output.find("--material E,nu is needed with a mesh"), std::string::npos) << sif.output;
  const auto mixed = run_command(BIN + " sif " + (d / "s.yaml").string() + " --material 1,0.3");
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_NE(mixed.output.find("go with a mesh"), std::string::npos) << mixed.output;
}
