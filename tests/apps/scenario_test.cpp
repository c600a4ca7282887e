// Scenario files: every key of shared/SCENARIO.md, exact messages for bad input,
// overrides, and runs of the pipeline through the library and the command.
#include "scenario.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/volume/validate.h"
#include "pipeline.h"
#include "surfaces.h"
#include "test_support.h"

namespace crackmesh {
namespace {

using app::load_scenario;
using app::Scenario;
namespace fs = std::filesystem;

const fs::path BRACKET = fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts/bracket.step";

// The message load_scenario throws for `text` (written to dir/s.yaml), or "" when it parses.
std::string error_of(const test::TempDir& dir, const std::string& text,
                     const std::vector<std::string>& overrides = {}) {
  test::write_text(dir / "s.yaml", text);
  try {
    load_scenario(dir / "s.yaml", overrides);
  } catch (const geometry::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, EveryKeyOfTheContractReads) {
  test::TempDir dir;
  fs::create_directories(dir / "cracks");
  test::write_text(dir / "cracks/curved.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string text = "model: " + BRACKET.string() + R"(
units: mm
mesh:
  size: 2.0
  min_size: 0.05
  max_size: 5.0
  curvature: 0.1
  grading: 0.3
  face_sizes: {3: 0.5, 7: 0.25}
  improve: false
  order: 2
  quarter_point: true
cracks:
  - {name: penny1, type: penny, center: [5, 10, 15], normal: [0, 0, 1], radius: 1.0, front_size: 0.05}
  - {name: ell1, type: ellipse, center: [5, 10, 15], normal: [0, 1, 1], major_axis: [1, 0, 0], a: 0.5, c: 1.0, front_size: 0.05}
  - {name: surf1, type: semi_ellipse, center: [50, 25, 10], normal: [1, 0, 0], depth_dir: [0, 0, -1], a: 2.0, c: 4.0, front_size: 0.1}
  - {name: corner1, type: quarter_ellipse, center: [0, 0, 10], normal: [0, 0, 1], axis_a: [1, 0, 0], axis_c: [0, 1, 0], a: 1.0, c: 1.5, front_size: 0.05}
  - {name: thru1, type: through, start: [0, 25, 0], normal: [0, 1, 0], direction: [1, 0, 0], length: 10, front_size: 0.2}
  - {name: custom1, type: surface, file: cracks/curved.obj, front_size: 0.05}
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [z_max], traction: [0, 0, 100]}
    - {faces: [z_min], traction: [0, 0, -100]}
  supports:
    - {faces: [3], fix: [x, y, z]}
outputs:
  - out/bracket.msh
  - out/bracket.inp
report: out/bracket.html
)";
  test::write_text(dir / "s.yaml", text);
  const Scenario s = load_scenario(dir / "s.yaml");
  EXPECT_EQ(s.model.file, BRACKET.lexically_normal());
  EXPECT_FALSE(s.model.primitive);
  EXPECT_EQ(s.units, "mm");
  EXPECT_EQ(s.mesh.size, 2.0);
  EXPECT_EQ(s.mesh.min_size, 0.05);
  EXPECT_EQ(s.mesh.max_size, 5.0);
  EXPECT_EQ(s.mesh.curvature, 0.1);
  EXPECT_EQ(s.mesh.grading, 0.3);
  EXPECT_EQ(s.mesh.face_sizes, (std::map<int, double>{{3, 0.5}, {7, 0.25}}));
  EXPECT_FALSE(s.mesh.improve);
  EXPECT_EQ(s.mesh.order, 2);
  EXPECT_TRUE(s.mesh.quarter_point);
  ASSERT_EQ(s.cracks.size(), 6u);
  const char* types[] = {"penny", "ellipse", "semi_ellipse", "quarter_ellipse", "through", "surface"};
  for (int i = 0; i < 6; ++i) EXPECT_STREQ(cracks::type_name(s.cracks[i].shape), types[i]);
  EXPECT_EQ(std::get<cracks::PennyCrack>(s.cracks[0].shape).radius, 1.0);
  EXPECT_EQ(std::get<cracks::EllipticalCrack>(s.cracks[1].shape).normal.z, 1.0);
  EXPECT_EQ(std::get<cracks::SemiEllipticalCrack>(s.cracks[2].shape).depth_dir.z, -1.0);
  EXPECT_EQ(std::get<cracks::QuarterEllipticalCrack>(s.cracks[3].shape).c, 1.5);
  EXPECT_EQ(std::get<cracks::ThroughCrack>(s.cracks[4].shape).length, 10.0);
  EXPECT_EQ(fs::path(std::get<cracks::SurfaceCrack>(s.cracks[5].shape).file),
            (dir / "cracks/curved.obj").lexically_normal());
  EXPECT_EQ(s.cracks[2].front_size, 0.1);
  EXPECT_EQ(s.crack_where[1].location, (dir / "s.yaml").string() + ":15:5");
  ASSERT_TRUE(s.analysis);
  EXPECT_EQ(s.analysis->young, 210000.0);
  EXPECT_EQ(s.analysis->poisson, 0.3);
  ASSERT_EQ(s.analysis->loads.size(), 2u);
  EXPECT_EQ(s.analysis->loads[1].faces, std::vector<std::string>{"z_min"});
  EXPECT_EQ(s.analysis->loads[1].traction.z, -100.0);
  ASSERT_EQ(s.analysis->supports.size(), 1u);
  EXPECT_EQ(s.analysis->supports[0].fix, (std::array<bool, 3>{true, true, true}));
  ASSERT_EQ(s.outputs.size(), 2u);
  EXPECT_EQ(s.outputs[1], dir / "out/bracket.inp");
  EXPECT_EQ(*s.report, dir / "out/bracket.html");
}

TEST(Scenario, PrimitivesRead) {
  test::TempDir dir;
  const char* tail = "mesh: {size: 1}\noutputs: [a.msh]\n";
  struct Case {
    std::string model;
    surface::Primitive::Kind kind;
  };
  for (const Case& c :
       {Case{"{primitive: box, size: [10, 20, 30]}", surface::Primitive::Kind::Box},
        Case{"{primitive: plate, size: [100, 50, 10]}", surface::Primitive::Kind::Box},
        Case{"{primitive: cylinder, radius: 5, height: 20}", surface::Primitive::Kind::Cylinder},
        Case{"{primitive: ct_specimen, width: 50, thickness: 25}", surface::Primitive::Kind::CtSpecimen}}) {
    test::write_text(dir / "s.yaml", "model: " + c.model + "\n" + tail);
    const Scenario s = load_scenario(dir / "s.yaml");
    ASSERT_TRUE(s.model.primitive) << c.model;
    EXPECT_EQ(s.model.primitive->kind, c.kind);
  }
  test::write_text(dir / "s.yaml", std::string("model: {primitive: plate, size: [100, 50, 10]}\n") + tail);
  EXPECT_EQ(load_scenario(dir / "s.yaml").model.primitive->size.y, 50.0);
}

TEST(Scenario, BadValuesNameFileLineColumnAndKey) {
  test::TempDir dir;
  const std::string f = (dir / "s.yaml").string();
  const std::string head = "model: {primitive: box, size: [1, 1, 1]}\nmesh:\n  size: 0.5\noutputs: [a.msh]\n";
  // The example of the contract.
  EXPECT_EQ(error_of(dir, head + "cracks:\n  - name: p\n    type: penny\n    center: [0, 0, 0]\n    normal: [0, 0, 1]\n"
                                 "    radius: abc\n    front_size: 0.1\n"),
            f + ":10:13: cracks[0].radius: expected a positive number, got \"abc\"");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh:\n  size: -2\noutputs: [a.msh]\n"),
            f + ":3:9: mesh.size: expected a positive number, got \"-2\"");
  EXPECT_EQ(error_of(dir, head + "cracks:\n  - {name: p, type: penny, center: [0, 0], normal: [0, 0, 1], radius: 1, "
                                 "front_size: 0.1}\n"),
            f + ":6:36: cracks[0].center: expected a list of 3 numbers, got a list");
  EXPECT_EQ(error_of(dir, head + "cracks:\n  - {name: p, type: penny, center: [0, 0, 0], normal: [0, 0, 0], radius: 1, "
                                 "front_size: 0.1}\n"),
            f + ":6:55: cracks[0].normal: expected a non-zero direction, got [0, 0, 0]");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1, order: 3}\noutputs: [a.msh]\n"),
            f + ":2:24: mesh.order: expected 1 or 2, got \"3\"");
  EXPECT_EQ(
      error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1, improve: maybe}\noutputs: [a.msh]\n"),
      f + ":2:26: mesh.improve: expected true or false, got \"maybe\"");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.stl]\n"),
            f + ":3:11: outputs[0]: unknown mesh format \".stl\" (expected .msh .vtu .inp .mesh)");
  EXPECT_EQ(error_of(dir, "model: part.step\nmesh: {size: 1}\noutputs: [a.msh]\n"),
            f + ":1:8: model: no such file " + (dir / "part.step").string());
  EXPECT_EQ(
      error_of(dir, "model: part.dwg\nmesh: {size: 1}\noutputs: [a.msh]\n"),
      f + ":1:8: model: unknown model format \".dwg\" (expected .step .stp .igs .iges .brep .stl .obj .off .mesh)");
  EXPECT_EQ(error_of(dir, "model: {primitive: sphere, radius: 1}\nmesh: {size: 1}\noutputs: [a.msh]\n"),
            f + ":1:20: model.primitive: unknown primitive \"sphere\" (expected box, plate, cylinder or ct_specimen)");
  EXPECT_EQ(error_of(dir,
                     "model: {primitive: ct_specimen, width: 50, thickness: 20, notch_length: 48}\nmesh: {size: 1}\n"
                     "outputs: [a.msh]\n"),
            f + ":1:73: model.notch_length: expected a length between 0.15 and 0.9 x width, got \"48\"");
  EXPECT_EQ(
      error_of(dir, head + "analysis:\n  material: {E: 1, nu: 0.7}\n  loads: [{faces: [top], traction: [0, 0, 1]}]\n"),
      f + ":6:24: analysis.material.nu: expected a Poisson ratio in (-1, 0.5), got \"0.7\"");
  // Not-a-number and infinity are named as such, and only the entry that is one.
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [10, 10, .nan]}\nmesh: {size: 1}\noutputs: [a.msh]\n"),
            f + ":1:40: model.size[2]: expected a number, got \".nan\" (not a finite number)");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [10, 0, 10]}\nmesh: {size: -.inf}\noutputs: [a.msh]\n"),
            f + ":1:36: model.size[1]: expected a positive number, got \"0\"\n" + f +
                ":2:14: mesh.size: expected a positive number, got \"-.inf\" (not a finite number)");
}

TEST(Scenario, UnknownKeysSuggestTheClosestAndMissingKeysAreNamed) {
  test::TempDir dir;
  const std::string f = (dir / "s.yaml").string();
  EXPECT_EQ(
      error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh:\n  szie: 2\noutputs: [a.msh]\n"),
      f + ":3:3: mesh.szie: unknown key; did you mean \"size\"?\n" + f + ":3:3: mesh: missing required key \"size\"");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutput: [a.msh]\n"),
            f + ":3:1: output: unknown key; did you mean \"outputs\"?\n" + f + ":1:1: outputs: missing required key");
  EXPECT_EQ(error_of(dir, "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.msh]\nzzz: 1\n"),
            f + ":4:1: zzz: unknown key");
  EXPECT_EQ(error_of(dir,
                     "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.msh]\ncracks:\n"
                     "  - {name: p, type: peny, radius: 1, front_size: 0.1}\n"),
            f + ":5:21: cracks[0].type: unknown crack type \"peny\" (expected penny, ellipse, semi_ellipse, "
                "quarter_ellipse, through or surface); did you mean \"penny\"?");
  EXPECT_EQ(error_of(dir,
                     "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.msh]\ncracks:\n"
                     "  - {name: p, type: penny, center: [0, 0, 0], normal: [0, 0, 1], radius: 1}\n"),
            f + ":5:5: cracks[0]: missing required key \"front_size\"");
  EXPECT_EQ(error_of(dir,
                     "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.msh]\ncracks:\n"
                     "  - {name: p, type: penny, center: [0, 0, 0], normal: [0, 0, 1], radius: 1, front_size: 1}\n"
                     "  - {name: p, type: penny, center: [0, 0, 0], normal: [0, 0, 1], radius: 1, front_size: 1}\n"),
            f + ":6:12: cracks[1].name: duplicate crack name \"p\" (first at " + f + ":5:12)");
  EXPECT_EQ(error_of(dir, "mesh: {size: 1, size: 2}\n"), f + ":1:1: model: missing required key\n" + f +
                                                             ":1:1: outputs: missing required key\n" + f +
                                                             ":1:17: mesh.size: duplicate key");
}

TEST(Scenario, SyntaxErrorsAndEmptyFiles) {
  test::TempDir dir;
  const std::string f = (dir / "s.yaml").string();
  EXPECT_EQ(error_of(dir, "model: [1, 2\nmesh: 3\n"), f + ":2:5: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(error_of(dir, "- 1\n- 2\n"), f + ":1:1: expected a map of scenario keys (model, mesh, ...) at the top");
  // Lists 5,000 deep: the parser's depth guard, said as such.
  EXPECT_EQ(error_of(dir, "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n"),
            f + ":1:10004: YAML nesting deeper than 500 levels (lists or maps inside each other)");
  EXPECT_EQ(error_of(dir, ""), f + ":1:1: model: missing required key\n" + f + ":1:1: mesh: missing required key\n" +
                                   f + ":1:1: outputs: missing required key");
  try {
    load_scenario(dir / "missing.yaml");
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(e.code(), geometry::ErrorCode::FileNotFound);
    EXPECT_EQ(std::string(e.what()), (dir / "missing.yaml").string() + ": no such file");
  }
}

TEST(Scenario, OverridesSetValuesAndAreNamedInMessages) {
  test::TempDir dir;
  const std::string text =
      "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 1}\noutputs: [a.msh]\ncracks:\n"
      "  - {name: p, type: penny, center: [0, 0, 0], normal: [0, 0, 1], radius: 1, front_size: 0.1}\n";
  test::write_text(dir / "s.yaml", text);
  const Scenario s = load_scenario(dir / "s.yaml", {"mesh.size=0.25", "cracks[0].radius=2.5", "cracks.0.center=[1,2,3]",
                                                    "mesh.max_size=4", "report=r.html"});
  EXPECT_EQ(s.mesh.size, 0.25);
  EXPECT_EQ(s.mesh.max_size, 4.0);
  EXPECT_EQ(std::get<cracks::PennyCrack>(s.cracks[0].shape).radius, 2.5);
  EXPECT_EQ(std::get<cracks::PennyCrack>(s.cracks[0].shape).center.y, 2.0);
  EXPECT_EQ(*s.report, dir / "r.html");
  EXPECT_EQ(error_of(dir, text, {"cracks[0].radius=abc"}),
            "--set cracks[0].radius=abc: cracks[0].radius: expected a positive number, got \"abc\"");
  EXPECT_EQ(error_of(dir, text, {"mesh.sise=2"}), "--set mesh.sise=2: mesh.sise: unknown key; did you mean \"size\"?");
  EXPECT_EQ(error_of(dir, text, {"cracks[3].radius=1"}), "--set cracks[3].radius=1: cracks[3]: the list has 1 entries");
  EXPECT_EQ(error_of(dir, text, {"mesh.size"}), "--set mesh.size: expected key.path=value");
  EXPECT_EQ(error_of(dir, text, {"mesh.size=[1"}).rfind("--set mesh.size=[1: the value is not valid YAML", 0), 0u);
}

TEST(Scenario, ClosestWord) {
  EXPECT_EQ(app::closest_word("szie", {"size", "min_size", "max_size"}), "size");
  EXPECT_EQ(app::closest_word("front_siz", {"name", "front_size"}), "front_size");
  EXPECT_EQ(app::closest_word("qqqqqq", {"size", "order"}), "");
}

// A scenario run through the library: outputs written and valid, faces named, JSON summary.
TEST(Pipeline, BoxPrimitiveRunsEndToEnd) {
  test::TempDir dir;
  test::write_text(dir / "s.yaml",
                   "model: {primitive: box, size: [4, 2, 1]}\nmesh: {size: 0.4}\n"
                   "analysis:\n  material: {E: 1000, nu: 0.3}\n  loads: [{faces: [x_max], traction: [1, 0, 0]}]\n"
                   "outputs: [out/box.msh, out/box.inp]\nreport: out/box.html\n");
  const Scenario s = load_scenario(dir / "s.yaml");
  app::RunOptions quiet;
  quiet.quiet = true;
  const app::RunSummary sum = app::run_scenario(s, quiet);
  ASSERT_EQ(sum.stages.size(), 7u);
  const char* stages[] = {"import", "triangulate", "cracks", "volume", "improve", "validate", "write"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(sum.stages[i].name, stages[i]);
  EXPECT_EQ(sum.cad_faces, 6);
  EXPECT_GT(sum.tets, 500);
  EXPECT_EQ(sum.regions, 1);
  EXPECT_EQ(sum.improved.inverted, 0);
  EXPECT_GT(sum.improved.alpha_min, 0.2);
  const geometry::TetMesh mesh = geometry::read_volume(dir / "out/box.msh");
  EXPECT_EQ(mesh.nb_tets(), sum.tets);
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 8.0, 1e-9);
  std::set<std::string> names;
  for (const auto& [id, name] : mesh.patch_names) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}));
  // Every point of a face named x_max lies on x = 4.
  std::size_t on_x_max = 0;
  for (std::size_t t = 0; t < mesh.boundary.size(); ++t) {
    if (mesh.patch_names.at(mesh.boundary_patch[t]) != "x_max") continue;
    ++on_x_max;
    for (geometry::Index v : mesh.boundary[t]) EXPECT_EQ(mesh.points[v].x, 4.0);
  }
  EXPECT_GT(on_x_max, 10u);
  EXPECT_TRUE(fs::exists(dir / "out/box.inp"));
  const std::string html = test::read_text(dir / "out/box.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("<polygon"), std::string::npos);  // the cut view
  const nlohmann::json j = nlohmann::json::parse(app::summary_json(sum));
  EXPECT_EQ(j["mesh"]["tets"], sum.tets);
  EXPECT_EQ(j["stages"].size(), 7u);
  EXPECT_EQ(j["quality"]["improved"]["tets"], sum.tets);
}

TEST(Pipeline, FailuresWriteNothingAndNameTheStage) {
  test::TempDir dir;
  // An open surface: the volume stage refuses it.
  test::write_text(dir / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  test::write_text(dir / "s.yaml", "model: open.obj\nmesh: {size: 0.4}\noutputs: [out/a.msh]\nreport: out/a.html\n");
  try {
    app::run_scenario(load_scenario(dir / "s.yaml"), app::RunOptions{false, true});
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("volume: the boundary cannot be meshed", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out/a.msh"));
  EXPECT_FALSE(fs::exists(dir / "out/a.html"));
  // A load on a face the model does not have.
  test::write_text(dir / "s.yaml",
                   "model: {primitive: cylinder, radius: 1, height: 2}\nmesh: {size: 0.5}\n"
                   "analysis:\n  material: {E: 1000, nu: 0.3}\n  loads: [{faces: [tops], traction: [1, 0, 0]}]\n"
                   "outputs: [out/a.msh]\n");
  try {
    app::run_scenario(load_scenario(dir / "s.yaml"), app::RunOptions{false, true});
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "s.yaml").string() +
                  ":5:11: analysis.loads[0].faces: the model has no face \"tops\"; did you mean \"top\"?");
  }
  EXPECT_FALSE(fs::exists(dir / "out/a.msh"));
}

TEST(Pipeline, CommandRunsAScenarioAndRefusesBadOnes) {
  test::TempDir dir;
  test::write_text(dir / "s.yaml",
                   "model: {primitive: cylinder, radius: 1, height: 2}\nmesh: {size: 0.4}\n"
                   "outputs: [out/c.vtu]\n");
  const auto ok = test::run_command(std::string(CRACKMESH_BIN) + " run " + (dir / "s.yaml").string() + " --json " +
                                    (dir / "out/summary.json").string() + " --set mesh.size=0.3");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("[4/7] volume"), std::string::npos) << ok.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "out/summary.json"));
  EXPECT_EQ(geometry::read_volume(dir / "out/c.vtu").nb_tets(), j["mesh"]["tets"].get<std::int64_t>());
  const auto check = test::run_command(std::string(CRACKMESH_BIN) + " run --check " + (dir / "s.yaml").string());
  EXPECT_EQ(check.exit_code, 0) << check.output;

  test::write_text(dir / "bad.yaml",
                   "model: {primitive: cylinder, radius: 1, height: 2}\nmesh: {size: abc}\n"
                   "outputs: [out/d.vtu]\n");
  const auto bad = test::run_command(std::string(CRACKMESH_BIN) + " run " + (dir / "bad.yaml").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find((dir / "bad.yaml").string() + ":2:14: mesh.size: expected a positive number, got \"abc\""),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir / "out/d.vtu"));
}

}  // namespace
}  // namespace crackmesh

namespace crackmesh {
namespace {

// Every bundled scenario runs and gives a valid mesh (outputs redirected to a temp folder).
TEST(Pipeline, EveryBundledScenarioRuns) {
  test::TempDir dir;
  const fs::path folder = fs::path(CRACKMESH_SOURCE_DIR) / "samples/scenarios";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  std::set<std::string> cracked;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const std::string stem = f.stem().string();
    const app::Scenario s = app::load_scenario(
        f, {"outputs=[" + (dir / (stem + ".msh")).string() + "]", "report=" + (dir / (stem + ".html")).string()});
    const app::RunSummary sum = app::run_scenario(s, app::RunOptions{false, true});
    EXPECT_GT(sum.tets, 1000);
    EXPECT_EQ(sum.improved.inverted, 0);
    EXPECT_EQ(sum.improved.zero_volume, 0);
    EXPECT_LT(sum.volume_error, 1e-9);
    // Tets left below alpha 0.1 are reported, each with the boundary triangle that limits it.
    EXPECT_EQ(sum.limited_tets, sum.improved.alpha_below_01);
    EXPECT_EQ(sum.worst_tets.size(), std::min<std::size_t>(5, static_cast<std::size_t>(sum.limited_tets)));
    for (const app::LimitedTet& t : sum.worst_tets) {
      EXPECT_LT(t.alpha, 0.1);
      EXPECT_GE(t.boundary_triangle, 0);
    }
    EXPECT_EQ(geometry::read_volume(dir / (stem + ".msh")).nb_tets(), sum.tets);
    EXPECT_TRUE(fs::exists(dir / (stem + ".html")));
    // A cracked sample: every crack in the summary, its front as a line of the file.
    EXPECT_EQ(sum.cracks.size(), s.cracks.size());
    if (!s.cracks.empty()) {
      cracked.insert(stem);
      EXPECT_EQ(geometry::read_volume(dir / (stem + ".msh")).lines.size(), s.cracks.size());
    }
  }
  // The issue's five: penny in a cube, semi-elliptical in a plate, corner crack at a bolt
  // hole (the demo), gear tooth root, CT specimen; a curved crack surface from a file; a
  // penny in an assembly; and an inclined penny and a surface crack to grow.
  EXPECT_EQ(cracked, (std::set<std::string>{"bent_surface_crack", "ct_specimen", "demo", "gear_root_crack",
                                            "inclined_penny_growth", "joint_penny", "penny_cube",
                                            "semi_elliptical_growth", "semi_elliptical_plate"}));
}

}  // namespace
}  // namespace crackmesh

namespace crackmesh {
namespace {

// Writes `yaml` as dir/s.yaml and runs it quietly.
app::RunSummary run_yaml(const test::TempDir& dir, const std::string& yaml) {
  test::write_text(dir / "s.yaml", yaml);
  return app::run_scenario(load_scenario(dir / "s.yaml"), app::RunOptions{false, true});
}

// Lengths are in the model's units: without `units` the run reports the model's (a STEP
// file in metres), and a scenario that names other units is refused at that field.
TEST(Pipeline, ScenarioUnitsFollowTheModel) {
  test::TempDir dir;
  ASSERT_EQ(std::system((std::string(CRACKMESH_MAKE_CAD_SAMPLES) + " --units " + dir.path().string() + " > /dev/null").c_str()), 0);
  const std::string body = "model: box_m.step\nmesh: {size: 5}\noutputs: [out/b.msh]\n";
  EXPECT_EQ(run_yaml(dir, body).units, "m");
  EXPECT_EQ(run_yaml(dir, "units: m\n" + body).units, "m");
  try {
    run_yaml(dir, "units: mm\n" + body);
    ADD_FAILURE() << "units: mm accepted for a model in metres";
  } catch (const geometry::Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:1:8: units: mm, but "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("box_m.step is in m"), std::string::npos) << e.what();
  }
}

// An assembly (samples/scenarios/joint_penny.yaml: four solids in contact, a penny crack
// in the plate): one region per solid in the file, the solids joined node for node where
// they touch. A surface-breaking crack whose plane meets an edge that two solids share is
// refused, saying so.
TEST(Pipeline, AssemblyScenario) {
  test::TempDir dir;
  const fs::path yaml = fs::path(CRACKMESH_SOURCE_DIR) / "samples/scenarios/joint_penny.yaml";
  const app::RunSummary sum = app::run_scenario(
      app::load_scenario(yaml, {"outputs=[" + (dir / "j.msh").string() + "]", "report=" + (dir / "j.html").string()}),
      app::RunOptions{false, true});
  EXPECT_EQ(sum.regions, 4);
  const geometry::TetMesh mesh = geometry::read_volume(dir / "j.msh");
  ASSERT_EQ(mesh.region.size(), mesh.tets.size());
  std::vector<std::set<geometry::Index>> regions_of(mesh.points.size());
  for (geometry::Index t = 0; t < mesh.nb_tets(); ++t)
    for (geometry::Index v : mesh.tets[t]) regions_of[v].insert(mesh.region[t]);
  std::set<geometry::Index> regions;
  int joined = 0;
  for (const auto& r : regions_of) {
    regions.insert(r.begin(), r.end());
    joined += r.size() > 1;
  }
  EXPECT_EQ(regions.size(), 4u);
  EXPECT_GT(joined, 50);  // the points of the three contact faces
  EXPECT_TRUE(volume::validate(mesh).ok()) << volume::validate(mesh).describe();
  try {
    run_yaml(dir,
             "model: " + (fs::path(CRACKMESH_SOURCE_DIR) / "samples/parts/joint.step").string() +
                 "\nmesh: {size: 3}\ncracks:\n  - {name: s, type: semi_ellipse, center: [50, 8, 0], normal: [1, 0, 0], "
                 "depth_dir: [0, 0, 1], a: 2, c: 3, front_size: 0.3}\noutputs: [out/s.msh]\n");
    ADD_FAILURE() << "a crack plane through a shared edge was accepted";
  } catch (const geometry::Error& e) {
    EXPECT_NE(std::string(e.what()).find("the crack plane cuts an edge that solids of the assembly share"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out/s.msh"));
}

// A penny crack in a box, through the whole pipeline: the crack's faces are named sets,
// the summary reports its front, and the mesh opens along it.
TEST(Pipeline, PennyCrackScenario) {
  test::TempDir dir;
  const app::RunSummary sum =
      run_yaml(dir,
               "model: {primitive: box, size: [4, 4, 4]}\nmesh: {size: 0.5}\n"
               "cracks:\n  - {name: p1, type: penny, center: [2, 2, 2], normal: [0, 1, 1], radius: 0.5, "
               "front_size: 0.05}\n"
               "outputs: [out/p.msh]\nreport: out/p.html\n");
  ASSERT_EQ(sum.cracks.size(), 1u);
  const app::CrackSummary& c = sum.cracks[0];
  EXPECT_EQ(c.name, "p1");
  EXPECT_TRUE(c.closed);
  EXPECT_GT(c.front_points, 60);
  EXPECT_LE(c.front_edge_max, 0.05 + 1e-9);
  EXPECT_GT(c.twins, 100);
  EXPECT_LT(c.front_element_size, 0.1);
  EXPECT_GT(sum.improved.alpha_min, 0.2);
  const geometry::TetMesh mesh = geometry::read_volume(dir / "out/p.msh");
  std::set<std::string> names;
  for (const auto& [id, name] : mesh.patch_names) names.insert(name);
  EXPECT_TRUE(names.count("p1_upper") && names.count("p1_lower"));
  // The front is a closed curve named p1_front through as many points as the summary says.
  ASSERT_EQ(mesh.lines.size(), 1u);
  EXPECT_EQ(mesh.lines[0].name, "p1_front");
  EXPECT_TRUE(mesh.lines[0].closed);
  EXPECT_EQ(static_cast<std::int64_t>(mesh.lines[0].points.size()), c.front_points);
  // Twins survive the file: two points at each crack position off the front.
  std::map<std::tuple<double, double, double>, int> at;
  for (const auto& p : mesh.points) ++at[{p.x, p.y, p.z}];
  std::int64_t doubled = 0;
  for (const auto& [p, n] : at) doubled += n == 2;
  EXPECT_EQ(doubled, c.twins);
  EXPECT_NE(test::read_text(dir / "out/p.html").find("Cut through the crack"), std::string::npos);
}

TEST(Pipeline, SemiEllipticalCrackScenario) {
  test::TempDir dir;
  const app::RunSummary sum =
      run_yaml(dir,
               "model: {primitive: plate, size: [10, 5, 2]}\nmesh: {size: 0.5}\n"
               "cracks:\n  - {name: s1, type: semi_ellipse, center: [5, 2.5, 2], normal: [1, 0, 0], "
               "depth_dir: [0, 0, -1], a: 0.6, c: 0.9, front_size: 0.06}\n"
               "outputs: [out/p.msh]\n");
  ASSERT_EQ(sum.cracks.size(), 1u);
  const app::CrackSummary& c = sum.cracks[0];
  EXPECT_EQ(c.type, "semi_ellipse");
  EXPECT_FALSE(c.closed);
  EXPECT_GE(c.front_points, 40);  // half the perimeter, 2.4, at 0.06
  EXPECT_LE(c.front_edge_max, 0.06 + 1e-9);
  EXPECT_GT(sum.improved.alpha_min, 0.2);
  EXPECT_EQ(sum.improved.alpha_below_01, 0);
  const geometry::TetMesh mesh = geometry::read_volume(dir / "out/p.msh");
  ASSERT_EQ(mesh.lines.size(), 1u);
  EXPECT_FALSE(mesh.lines[0].closed);
  // The mouth opens on the top face: its points off the front ends are there twice.
  std::map<std::pair<double, double>, int> at;
  for (const auto& p : mesh.points)
    if (p.z == 2.0 && p.x == 5.0) ++at[{p.x, p.y}];
  int doubled = 0;
  for (const auto& [p, n] : at) doubled += n == 2;
  EXPECT_GE(doubled, 10);
}

TEST(Pipeline, CurvedCracksFromFiles) {
  // A bent semi-elliptical crack surface, half of it above the plate's top face, then a bent
  // embedded one: the front must never build on a face of crack points lying along a curved
  // crack (it once did, leaving slivers only flat tets of crack points could fill: the
  // front stuck on the first).
  test::TempDir dir;
  geometry::write_surface(samples::bent_ellipse_crack(50, 0.02, 50, 10, 5, 3.9, 16, 128), dir / "breaking.obj");
  geometry::write_surface(samples::bent_ellipse_crack(50, 0.05, 50, 5, 4, 3, 8, 48), dir / "embedded.obj");
  const std::string plate = "model: {primitive: plate, size: [100, 100, 10]}\nmesh: {size: 4}\n";
  const app::RunSummary breaking =
      run_yaml(dir, plate + "cracks: [{name: bent, type: surface, file: breaking.obj, front_size: 0.2}]\n" +
                        "outputs: [out/b.msh]\n");
  ASSERT_EQ(breaking.cracks.size(), 1u);
  EXPECT_FALSE(breaking.cracks[0].closed);
  EXPECT_GE(breaking.cracks[0].front_points, 60);  // half the border, about 14, at 0.2
  EXPECT_LE(breaking.cracks[0].front_edge_max, 0.2 + 1e-9);
  EXPECT_EQ(breaking.improved.alpha_below_01, 0);
  EXPECT_GT(breaking.improved.alpha_min, 0.25);
  EXPECT_EQ(geometry::read_volume(dir / "out/b.msh").lines.size(), 1u);
  const app::RunSummary embedded =
      run_yaml(dir, plate + "cracks: [{name: inside, type: surface, file: embedded.obj, front_size: 0.2}]\n" +
                        "outputs: [out/e.msh]\n");
  ASSERT_EQ(embedded.cracks.size(), 1u);
  EXPECT_TRUE(embedded.cracks[0].closed);
  EXPECT_GE(embedded.cracks[0].front_points, 111);  // meshed again: the border, 22.1 long, at 0.2
  EXPECT_LE(embedded.cracks[0].front_edge_max, 0.2 + 1e-9);
  EXPECT_EQ(embedded.improved.alpha_below_01, 0);
  EXPECT_GT(embedded.improved.alpha_min, 0.25);
}

TEST(Pipeline, ThroughCrackInACompactTensionSpecimen) {
  test::TempDir dir;
  const app::RunSummary sum =
      run_yaml(dir,
               "model: {primitive: ct_specimen, width: 50, thickness: 12.5}\nmesh: {size: 3}\n"
               "cracks:\n  - {name: c1, type: through, start: [22.5, 0, 6.25], normal: [0, 1, 0], "
               "direction: [1, 0, 0], length: 5, front_size: 0.3}\n"
               "outputs: [out/ct.msh]\n");
  ASSERT_EQ(sum.cracks.size(), 1u);
  const app::CrackSummary& c = sum.cracks[0];
  EXPECT_FALSE(c.closed);
  EXPECT_GE(c.front_points, 43);  // 12.5 thick at 0.3
  EXPECT_GT(c.twins, 100);
  // 0.375 measured (0.19 without point removal: an inner point wedged 0.25 under the top
  // face at the hole's rim, whose ball no move raises).
  EXPECT_GT(sum.improved.alpha_min, 0.3);
  const geometry::TetMesh mesh = geometry::read_volume(dir / "out/ct.msh");
  ASSERT_EQ(mesh.lines.size(), 1u);
  // The front: straight through the thickness at x = 22.5 + 5, from one side face to the other.
  const auto& f = mesh.lines[0].points;
  for (geometry::Index v : f) {
    EXPECT_NEAR(mesh.points[v].x, 27.5, 1e-12);
    EXPECT_NEAR(mesh.points[v].y, 0.0, 1e-12);
  }
  EXPECT_EQ(std::min(mesh.points[f.front()].z, mesh.points[f.back()].z), 0.0);
  EXPECT_EQ(std::max(mesh.points[f.front()].z, mesh.points[f.back()].z), 12.5);
  // The crack opens up to the notch: its tip face holds twinned points along y = 0.
  int on_tip = 0;
  for (const auto& p : mesh.points) on_tip += p.x == 22.5 && p.y == 0.0;
  EXPECT_GE(on_tip, 2 * 5);
}

TEST(Pipeline, QuadraticTetsWithQuarterPointsAtTheFront) {
  test::TempDir dir;
  const app::RunSummary sum =
      run_yaml(dir,
               "model: {primitive: cylinder, radius: 5, height: 10}\n"
               "mesh: {size: 1.5, order: 2, quarter_point: true}\n"
               "cracks:\n  - {name: p, type: penny, center: [0, 0, 5], normal: [0, 0, 1], radius: 1.5, "
               "front_size: 0.2}\n"
               "outputs: [out/q.inp, out/q.msh]\n");
  const geometry::TetMesh m = geometry::read_volume(dir / "out/q.msh");
  ASSERT_TRUE(m.quadratic());
  EXPECT_EQ(m.nb_tets(), sum.tets);
  const geometry::TetMesh inp = geometry::read_volume(dir / "out/q.inp");
  EXPECT_EQ(inp.edge_points, m.edge_points);
  // The deck names the elements at the front: as many as the summary counts.
  const std::string deck = test::read_text(dir / "out/q.inp");
  const std::size_t at = deck.find("*ELSET, ELSET=p_front_elements\n");
  ASSERT_NE(at, std::string::npos);
  const std::string list = deck.substr(at, deck.find('*', at + 1) - at);
  EXPECT_EQ(static_cast<std::int64_t>(std::count(list.begin(), list.end(), ',') +
                                      std::count(list.begin(), list.end(), '\n') - 1 - 1),
            sum.cracks[0].front_tets);
  // Edges leaving the front have their point a quarter of the way; boundary points on the
  // curved side lie on the cylinder.
  ASSERT_EQ(m.lines.size(), 1u);
  const std::set<geometry::Index> front(m.lines[0].points.begin(), m.lines[0].points.end());
  std::int64_t quarter = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int e = 0; e < 6; ++e) {
      const geometry::Index a = m.tets[t][geometry::TET_EDGES[e][0]], b = m.tets[t][geometry::TET_EDGES[e][1]];
      if (front.count(a) == front.count(b)) continue;
      const geometry::Vec3 tip = m.points[front.count(a) ? a : b], other = m.points[front.count(a) ? b : a];
      EXPECT_NEAR(geometry::distance(m.points[m.edge_points[t][e]], tip), 0.25 * geometry::distance(tip, other), 1e-9);
      ++quarter;
    }
  EXPECT_GT(quarter, 100);
  double off_side = 0.0;
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    if (m.patch_names.at(m.boundary_patch[b]) == "side")
      for (geometry::Index v : m.boundary_edge_points[b])
        off_side = std::max(off_side, std::fabs(std::hypot(m.points[v].x, m.points[v].y) - 5.0));
  EXPECT_LT(off_side, 1e-9);
  // .mesh cannot hold them: refused before any work.
  test::write_text(dir / "t.yaml",
                   "model: {primitive: box, size: [1, 1, 1]}\nmesh: {size: 0.5, order: 2}\n"
                   "outputs: [out/t.mesh]\n");
  try {
    app::run_scenario(load_scenario(dir / "t.yaml"), app::RunOptions{false, true});
    FAIL() << "no error";
  } catch (const geometry::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Medit .mesh holds linear tets only"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out/t.mesh"));
}

TEST(Pipeline, MouthInACurvedFace) {
  // A semi-elliptical crack from a cylinder's side: its mouth is an arc of the side face,
  // which is re-triangulated in its CAD parameters.
  test::TempDir dir;
  const app::RunSummary sum =
      run_yaml(dir,
               "model: {primitive: cylinder, radius: 5, height: 10}\nmesh: {size: 1}\n"
               "cracks:\n  - {name: s1, type: semi_ellipse, center: [5, 0, 5], normal: [0, 0, 1], "
               "depth_dir: [-1, 0, 0], a: 1, c: 1.5, front_size: 0.1}\n"
               "outputs: [out/p.msh]\n");
  ASSERT_EQ(sum.cracks.size(), 1u);
  EXPECT_FALSE(sum.cracks[0].closed);
  EXPECT_GT(sum.improved.alpha_min, 0.2);  // 0.43 measured
  const geometry::TetMesh mesh = geometry::read_volume(dir / "out/p.msh");
  ASSERT_EQ(mesh.lines.size(), 1u);
  // The front's ends lie on the side's triangles, in the plane z = 5: at radius 5 within
  // their chords' sag (edges of at most 4/3 of the side's size, 0.73 from its curvature, on
  // radius 5: 0.024).
  for (geometry::Index v : {mesh.lines[0].points.front(), mesh.lines[0].points.back()}) {
    const geometry::Vec3 p = mesh.points[v];
    EXPECT_NEAR(std::hypot(p.x, p.y), 5.0, 0.025);
    EXPECT_NEAR(p.z, 5.0, 1e-12);
  }
  // Its points on the side off the ends are twinned: the mouth opens.
  std::map<std::tuple<double, double, double>, int> at;
  for (const auto& p : mesh.points)
    if (std::fabs(p.z - 5.0) < 1e-12 && std::hypot(p.x, p.y) > 4.975) ++at[{p.x, p.y, p.z}];
  int doubled = 0;
  for (const auto& [p, n] : at) doubled += n == 2;
  EXPECT_GE(doubled, 10);
}

}  // namespace
}  // namespace crackmesh
