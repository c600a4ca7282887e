// Crack surfaces, their insertion with twins, and volume meshes that open along them.
#include "crackmesh/cracks/insert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/surface/cad.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "surfaces.h"

using namespace crackmesh;
using cracks::CrackSpec;

namespace {

CrackSpec penny(const std::string& name, geometry::Vec3 centre, geometry::Vec3 normal, double r, double h) {
  return {name, cracks::PennyCrack{centre, normal, r}, h};
}

// Points of the volume mesh's tets by side, for the opening checks.
void expect_opens(const geometry::TetMesh& mesh, const geometry::CrackedSurface& cs) {
  const auto report = volume::validate(mesh, cs);
  EXPECT_TRUE(report.ok()) << report.describe();
  EXPECT_EQ(report.two_sided_tets, 0);
}

// Improvement told the crack sides, as the pipeline does.
void improve_cracked(geometry::TetMesh& mesh, const geometry::CrackedSurface& cs) {
  volume::ImproveParams params;
  params.point_side = cs.point_side;
  volume::improve(mesh, params);
}

}  // namespace

TEST(CrackMesh, PennyIsGradedTowardItsFront) {
  const auto c = cracks::mesh_crack(penny("p", {0, 0, 0}, {0, 0, 1}, 1.0, 0.02), {0.3, 0.2});
  // The front: a closed loop on the circle, points about front_size apart.
  ASSERT_GT(c.front.points.size(), 300u);
  for (geometry::Index v : c.front.points) EXPECT_NEAR(geometry::norm(c.mesh.points[v]), 1.0, 1e-14);
  // Edges near the front are near front_size, those near the centre near the far size.
  double near_front = 0, near_centre = 1e9;
  for (const auto& t : c.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto &a = c.mesh.points[t[k]], &b = c.mesh.points[t[(k + 1) % 3]];
      const double r = geometry::norm(0.5 * (a + b)), l = geometry::distance(a, b);
      if (r > 0.99) near_front = std::max(near_front, l);
      if (r < 0.2) near_centre = std::min(near_centre, l);
    }
  EXPECT_LT(near_front, 0.04);
  EXPECT_GT(near_centre, 0.05);
  // Normal +z, and no edge joins two front points except the front's own.
  std::set<geometry::Index> front(c.front.points.begin(), c.front.points.end());
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : c.mesh.triangles) {
    const auto n =
        geometry::cross(c.mesh.points[t[1]] - c.mesh.points[t[0]], c.mesh.points[t[2]] - c.mesh.points[t[0]]);
    EXPECT_GT(n.z, 0);
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      ++edges[{a, b}];
    }
  }
  for (const auto& [e, n] : edges) {
    if (front.count(e.first) && front.count(e.second)) {
      EXPECT_EQ(n, 1) << "chord " << e.first << "-" << e.second;
    }
  }
}

TEST(CrackInsert, PennyInACubeMeshesAndOpens) {
  const geometry::SurfaceMesh cube = samples::box_surface({1, 1, 1}, 10, 10, 10);
  const CrackSpec spec = penny("penny", {0.5, 0.5, 0.5}, {0, 0, 1}, 0.1, 0.01);  // a/L = 0.1
  const geometry::CrackedSurface cs = cracks::insert(cube, {spec}, {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 1u);
  EXPECT_TRUE(cs.fronts[0].closed);
  // Every crack point off the front has a twin at the same place.
  std::size_t twins = 0;
  for (std::size_t v = 0; v < cs.twin.size(); ++v)
    if (cs.twin[v] != geometry::NO_INDEX) {
      ++twins;
      EXPECT_EQ(cs.surface.points[v], cs.surface.points[cs.twin[v]]);
    }
  const std::size_t crack_points = cs.surface.points.size() - cube.points.size();
  // Crack points: n upper ones and a twin for each of the n - f off the front.
  EXPECT_EQ(twins, crack_points - cs.fronts[0].points.size());
  EXPECT_GT(twins, 100u);
  EXPECT_EQ(volume::check_boundary(cs), "");
  volume::MesherStats stats;
  geometry::TetMesh mesh = volume::generate(cs, {}, &stats);
  expect_opens(mesh, cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  const auto q = geometry::quality_stats(mesh);
  EXPECT_NEAR(q.volume, 1.0, 1e-12);
  EXPECT_GT(q.alpha_min, 0.3);  // 0.42 measured
  EXPECT_GT(q.alpha_mean, 0.8);
}

TEST(CrackInsert, InclinedEllipseInACylinderMeshesAndOpens) {
  const geometry::SurfaceMesh cylinder = samples::cylinder_surface({0, 0, 0}, {0, 0, 1}, 1.0, 4.0, 32);
  const CrackSpec spec{"ell", cracks::EllipticalCrack{{0.05, -0.03, 2.0}, {0, 1, 1}, {1, 0, 0}, 0.25, 0.5}, 0.02};
  const geometry::CrackedSurface cs = cracks::insert(cylinder, {spec}, {0.3, 0.12});
  geometry::TetMesh mesh = volume::generate(cs);
  expect_opens(mesh, cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  const auto q = geometry::quality_stats(mesh);
  EXPECT_GT(q.alpha_min, 0.2);  // 0.29 measured
  EXPECT_GT(q.alpha_mean, 0.8);
}

TEST(CrackInsert, TwoPennyCracksInOneBlock) {
  const geometry::SurfaceMesh block = samples::box_surface({2, 1, 1}, 16, 8, 8);
  const geometry::CrackedSurface cs = cracks::insert(
      block,
      {penny("left", {0.5, 0.5, 0.5}, {0, 0, 1}, 0.2, 0.02), penny("right", {1.5, 0.5, 0.5}, {1, 0, 1}, 0.2, 0.02)},
      {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 2u);
  EXPECT_EQ(cs.crack_names, (std::vector<std::string>{"left", "right"}));
  std::set<std::string> names;
  for (const auto& [id, name] : cs.surface.patch_names) names.insert(name);
  EXPECT_TRUE(names.count("left_upper") && names.count("left_lower") && names.count("right_upper") &&
              names.count("right_lower"));
  geometry::TetMesh mesh = volume::generate(cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 2.0, 1e-12);
}

TEST(CrackInsert, BadCracksAreRefusedByName) {
  const geometry::SurfaceMesh cube = samples::box_surface({1, 1, 1}, 8, 8, 8);
  auto message = [&](const std::vector<CrackSpec>& specs) {
    try {
      cracks::insert(cube, specs, {0.3, 0.1});
    } catch (const geometry::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({penny("out", {3, 3, 3}, {0, 0, 1}, 0.2, 0.02)}), "crack out lies outside the body");
  EXPECT_EQ(
      message({penny("cut", {0.9, 0.5, 0.5}, {0, 0, 1}, 0.3, 0.02)}).rfind("crack cut meets the body's boundary", 0),
      0u);
  EXPECT_EQ(message({penny("near", {0.5, 0.5, 0.5}, {0, 0, 1}, 0.45, 0.1)}).rfind("crack near comes within", 0), 0u);
  EXPECT_EQ(
      message({penny("a", {0.5, 0.5, 0.5}, {0, 0, 1}, 0.2, 0.02), penny("b", {0.5, 0.5, 0.5}, {1, 0, 0}, 0.2, 0.02)}),
      "cracks a and b meet");
  EXPECT_EQ(
      message({penny("big", {0.5, 0.5, 0.5}, {0, 0, 1}, 0.2, 0.15)}),
      "crack big: front_size 0.150000 is too large for a crack of smaller semi-axis 0.200000 (at most half of it)");
  EXPECT_EQ(message({{"s", cracks::SemiEllipticalCrack{{0.5, 0.5, 1}, {1, 0, 0}, {0, 0, -1}, 0.2, 0.3}, 0.02}}),
            "crack s: inserting a semi_ellipse crack is not implemented yet (penny, ellipse and surface are)");
}

namespace {
// A part-cylindrical crack (radius 2, 60 degrees, 0.6 high) through (2, 2, 2), as OBJ.
std::string curved_crack_obj() {
  std::string s;
  const int nt = 24, nz = 12;
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i <= nt; ++i) {
      const double t = (-30.0 + 60.0 * i / nt) * M_PI / 180.0, z = 2.0 - 0.3 + 0.6 * j / nz;
      s += "v " + std::to_string(2.0 + 2.0 * std::cos(t) - 2.0) + " " + std::to_string(2.0 + 2.0 * std::sin(t)) + " " +
           std::to_string(z) + "\n";
    }
  auto id = [&](int i, int j) { return std::to_string(j * (nt + 1) + i + 1); };
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nt; ++i) {
      s += "f " + id(i, j) + " " + id(i + 1, j) + " " + id(i + 1, j + 1) + "\n";
      s += "f " + id(i, j) + " " + id(i + 1, j + 1) + " " + id(i, j + 1) + "\n";
    }
  return s;
}
}  // namespace

TEST(CrackInsert, CurvedCrackFromAFileMeshesAndOpens) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "crackmesh_curved_crack.obj";
  {
    std::ofstream out(file);
    out << curved_crack_obj();
  }
  const geometry::SurfaceMesh block = samples::box_surface({4, 4, 4}, 16, 16, 16);
  const CrackSpec spec{"curved", cracks::SurfaceCrack{file.string()}, 0.05};
  const geometry::CrackedSurface cs = cracks::insert(block, {spec}, {0.3, 0.25});
  std::filesystem::remove(file);
  ASSERT_EQ(cs.fronts.size(), 1u);
  EXPECT_EQ(cs.fronts[0].points.size(), 2u * (24 + 12));  // the grid's border, corners split off by no chord
  geometry::TetMesh mesh = volume::generate(cs);
  expect_opens(mesh, cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 64.0, 1e-11);
  EXPECT_GT(geometry::quality_stats(mesh).alpha_min, 0.1);
}

TEST(CrackInsert, BadCrackSurfacesAreRefused) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const geometry::SurfaceMesh block = samples::box_surface({4, 4, 4}, 8, 8, 8);
  auto message = [&](const std::string& obj) {
    const std::filesystem::path file = dir / "crackmesh_bad_crack.obj";
    {
      std::ofstream out(file);
      out << obj;
    }
    try {
      cracks::insert(block, {{"c", cracks::SurfaceCrack{file.string()}, 0.05}}, {0.3, 0.5});
    } catch (const geometry::Error& e) {
      std::filesystem::remove(file);
      return std::string(e.what());
    }
    std::filesystem::remove(file);
    return std::string();
  };
  const std::string f = (dir / "crackmesh_bad_crack.obj").string();
  // Two triangles with opposite orientations across their shared edge.
  EXPECT_EQ(
      message("v 1 1 2\nv 3 1 2\nv 3 3 2\nv 1 3 2\nf 1 2 3\nf 1 4 3\n"),
      "crack c (" + f + "): edge (2, 0) is used twice in one direction (non-manifold or inconsistently oriented)");
  // Two separate squares: two border loops.
  EXPECT_EQ(message("v 1 1 2\nv 1.5 1 2\nv 1.5 1.5 2\nv 2.5 2.5 2\nv 3 2.5 2\nv 3 3 2\nf 1 2 3\nf 4 5 6\n"),
            "crack c (" + f + "): its border has several loops; an embedded crack has one front");
  EXPECT_EQ(message("v 1 1 2\nv 1 1 2\nv 3 3 2\nf 1 2 3\n").rfind("crack c (" + f + "): triangle 0 is degenerate", 0),
            0u);
  EXPECT_EQ(message("v 1 1 2\n").rfind("crack c: ", 0), 0u);
}

// A penny crack in a real CAD part (skipped without ../shared/corpus): placed at the first
// point of a grid over the part's box that lies inside it, clear of its boundary by twice
// the radius.
TEST(CrackInsert, PennyCrackInACorpusPart) {
  const std::filesystem::path part = std::filesystem::path(CRACKMESH_SHARED_DIR) / "corpus/occt_xr1-tc-blt.stp";
  if (!std::filesystem::exists(part)) GTEST_SKIP() << "no " << part;
  const surface::CadModel model = surface::import_cad(part);
  surface::TriangulationParams tp;
  tp.remesh = true;
  const geometry::SurfaceMesh body = surface::triangulate(model, tp);
  const geometry::Box3 box = model.info().box;
  const geometry::Vec3 e = box.extent();
  const double radius = 0.06 * std::min({e.x, e.y, e.z});
  std::optional<geometry::Vec3> centre;
  for (int i = 1; i < 8 && !centre; ++i)
    for (int j = 1; j < 8 && !centre; ++j)
      for (int k = 1; k < 8 && !centre; ++k) {
        const geometry::Vec3 c{box.min.x + e.x * i / 8, box.min.y + e.y * j / 8, box.min.z + e.z * k / 8};
        try {
          cracks::insert(body, {penny("probe", c, {0, 0, 1}, 2 * radius, 0.4 * radius)}, {0.3, 2 * radius});
          centre = c;
        } catch (const geometry::Error&) {
        }
      }
  ASSERT_TRUE(centre) << "no room for a crack in " << part;
  const geometry::CrackedSurface cs =
      cracks::insert(body, {penny("p", *centre, {0, 0, 1}, radius, 0.1 * radius)}, {0.3, box.diagonal() / 25.0});
  geometry::TetMesh mesh = volume::generate(cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  EXPECT_GT(geometry::quality_stats(mesh).alpha_min, 0.05);
}
