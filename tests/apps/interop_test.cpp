// What we write opens in other tools: meshio reads every volume format with the right
// counts, and gmsh opens our .msh and finds it coherent.
#include <gtest/gtest.h>

#include "crackmesh/geometry/io.h"
#include "structured_box.h"
#include "test_support.h"

using namespace crackmesh;
using test::run_command;

namespace {
geometry::TetMesh sample() {
  samples::BoxParams p;
  p.nx = 3;
  p.ny = 2;
  p.nz = 2;
  p.jitter = 0.1;
  auto m = samples::structured_box(p);
  m.patch_names = {{0, "x_min"}};
  return m;
}
}  // namespace

TEST(Interop, MeshioReadsEveryVolumeFormat) {
  if (!test::has_python_module("meshio")) GTEST_SKIP() << "python3-meshio is not installed";
  test::TempDir d;
  const auto m = sample();
  test::write_text(d / "count.py",
                   "import sys, meshio\n"
                   "m = meshio.read(sys.argv[1])\n"
                   "n = lambda t: sum(len(c.data) for c in m.cells if c.type == t)\n"
                   "print(len(m.points), n('tetra'), n('triangle'))\n");
  for (const std::string ext : {".msh", ".vtu", ".inp", ".mesh"}) {
    const auto path = d / ("m" + ext);
    geometry::write_volume(m, path);
    const auto r = run_command("/usr/bin/python3 " + (d / "count.py").string() + " " + path.string());
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.output;
    const std::string triangles = ext == ".inp" ? "0" : std::to_string(m.boundary.size());  // .inp: faces are sets
    EXPECT_NE(r.output.find(std::to_string(m.points.size()) + " " + std::to_string(m.tets.size()) + " " + triangles),
              std::string::npos)
        << ext << ": " << r.output;
  }
}

TEST(Interop, GmshOpensOurMsh) {
  if (run_command("command -v gmsh").exit_code != 0) GTEST_SKIP() << "gmsh is not installed";
  test::TempDir d;
  const auto m = sample();
  geometry::write_msh(m, d / "m.msh");
  const auto r = run_command("gmsh " + (d / "m.msh").string() + " -check -nopopup");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("Error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::to_string(m.points.size()) + " nodes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::to_string(m.tets.size() + m.boundary.size()) + " elements"), std::string::npos)
      << r.output;
  if (test::has_python_module("gmsh")) {
    test::write_text(d / "g.py",
                     "import sys, gmsh\n"
                     "gmsh.initialize(); gmsh.option.setNumber('General.Terminal', 0)\n"
                     "gmsh.open(sys.argv[1])\n"
                     "t, tags, nodes = gmsh.model.mesh.getElements(3)\n"
                     "names = [gmsh.model.getPhysicalName(d, t) for d, t in gmsh.model.getPhysicalGroups()]\n"
                     "print(sum(len(x) for x in tags), ' '.join(names))\n");
    const auto g = run_command("/usr/bin/python3 " + (d / "g.py").string() + " " + (d / "m.msh").string());
    EXPECT_EQ(g.exit_code, 0) << g.output;
    EXPECT_NE(g.output.find(std::to_string(m.tets.size()) + " x_min patch_1"), std::string::npos) << g.output;
  }
}
