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
#include "crackmesh/geometry/io.h"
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
}

namespace {

// The invariants of a surface-breaking crack's insertion: an open front whose two ends
// are body points, every crack point off the front twinned, the mouth's body points
// twinned (the body's triangles use both copies), a valid cracked boundary; then the
// volume mesh opens along the crack before and after improvement.
struct BrokenFigures {
  std::size_t front_points = 0, mouth_points = 0;
  double alpha_min = 0.0, alpha_mean = 0.0;
};
BrokenFigures expect_broken(const geometry::SurfaceMesh& body, const CrackSpec& spec, double far_size) {
  const geometry::CrackedSurface cs = cracks::insert(body, {spec}, {0.3, far_size});
  BrokenFigures out;
  EXPECT_EQ(volume::check_boundary(cs), "");
  EXPECT_EQ(cs.fronts.size(), 1u);
  if (cs.fronts.size() != 1) return out;
  const geometry::CrackFront& front = cs.fronts[0];
  EXPECT_FALSE(front.closed);
  out.front_points = front.points.size();
  std::vector<char> body_point(cs.surface.points.size(), 0);
  for (std::size_t t = 0; t < cs.surface.triangles.size(); ++t)
    if (cs.side[t] == 0)
      for (geometry::Index v : cs.surface.triangles[t]) body_point[v] = 1;
  EXPECT_TRUE(body_point[front.points.front()] && body_point[front.points.back()]);
  for (std::size_t k = 1; k + 1 < front.points.size(); ++k) EXPECT_FALSE(body_point[front.points[k]]);
  for (std::size_t v = 0; v < cs.twin.size(); ++v) {
    if (cs.twin[v] == geometry::NO_INDEX) continue;
    EXPECT_EQ(cs.surface.points[v], cs.surface.points[cs.twin[v]]);
    EXPECT_EQ(cs.point_side[v], -cs.point_side[cs.twin[v]]);
    if (body_point[v]) {
      EXPECT_TRUE(body_point[cs.twin[v]]) << "the mouth opens: both copies bound the body";
      out.mouth_points += cs.point_side[v] > 0;
    }
  }
  // Twins: one for every point of the upper crack faces off the front, no more.
  std::set<geometry::Index> upper;
  for (std::size_t t = 0; t < cs.surface.triangles.size(); ++t)
    if (cs.side[t] > 0) upper.insert(cs.surface.triangles[t].begin(), cs.surface.triangles[t].end());
  std::size_t twinned = 0;
  for (std::size_t v = 0; v < cs.twin.size(); ++v) twinned += cs.twin[v] != geometry::NO_INDEX && cs.point_side[v] > 0;
  EXPECT_EQ(twinned, upper.size() - front.points.size());
  geometry::TetMesh mesh = volume::generate(cs);
  expect_opens(mesh, cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  const auto q = geometry::quality_stats(mesh);
  out.alpha_min = q.alpha_min;
  out.alpha_mean = q.alpha_mean;
  return out;
}

}  // namespace

TEST(CrackInsert, SemiEllipticalSurfaceCrackInAPlate) {
  // The crack plane x = 1 runs through a row of the box's grid points.
  const geometry::SurfaceMesh plate = samples::box_surface({2, 1, 1}, 20, 10, 10);
  const CrackSpec spec{"s", cracks::SemiEllipticalCrack{{1, 0.5, 1}, {1, 0, 0}, {0, 0, -1}, 0.3, 0.4}, 0.03};
  const geometry::CrackedSurface cs = cracks::insert(plate, {spec}, {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 1u);
  // The front: on the half ellipse below the top face, its ends on the top face at y = 0.5 -+ c.
  const auto& f = cs.fronts[0].points;
  const auto& P = cs.surface.points;
  for (geometry::Index v : f) {
    EXPECT_NEAR(P[v].x, 1.0, 1e-12);
    const double u = (P[v].y - 0.5) / 0.4, w = (P[v].z - 1.0) / 0.3;
    EXPECT_NEAR(u * u + w * w, 1.0, 1e-9);
    EXPECT_LE(P[v].z, 1.0);
  }
  EXPECT_NEAR(std::min(P[f.front()].y, P[f.back()].y), 0.1, 1e-12);
  EXPECT_NEAR(std::max(P[f.front()].y, P[f.back()].y), 0.9, 1e-12);
  EXPECT_EQ(P[f.front()].z, 1.0);
  EXPECT_EQ(P[f.back()].z, 1.0);
  const BrokenFigures b = expect_broken(plate, spec, 0.1);
  // Half the ellipse's perimeter (1.11) at 0.03: at least 37 front edges.
  EXPECT_GE(b.front_points, 38u);
  EXPECT_LE(b.front_points, 80u);
  EXPECT_GE(b.mouth_points, 10u);
  EXPECT_GT(b.alpha_min, 0.25);
  EXPECT_GT(b.alpha_mean, 0.78);
}

TEST(CrackInsert, QuarterEllipticalCornerCrack) {
  const geometry::SurfaceMesh cube = samples::box_surface({1, 1, 1}, 10, 10, 10);
  const CrackSpec spec{"q", cracks::QuarterEllipticalCrack{{0, 0, 0.5}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 0.3, 0.4}, 0.03};
  const geometry::CrackedSurface cs = cracks::insert(cube, {spec}, {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 1u);
  const auto& f = cs.fronts[0].points;
  const auto& P = cs.surface.points;
  // From (0.3, 0, 0.5) on y = 0 to (0, 0.4, 0.5) on x = 0, in either order.
  const geometry::Vec3 e0 = P[f.front()], e1 = P[f.back()];
  const bool forward = e0.y == 0.0;
  EXPECT_EQ(forward ? e0 : e1, (geometry::Vec3{0.3, 0, 0.5}));
  EXPECT_EQ(forward ? e1 : e0, (geometry::Vec3{0, 0.4, 0.5}));
  // The corner of the mouth, on the box's edge, opens too.
  int at_corner = 0;
  for (const auto& p : P) at_corner += p == geometry::Vec3{0, 0, 0.5};
  EXPECT_EQ(at_corner, 2);
  const BrokenFigures b = expect_broken(cube, spec, 0.1);
  EXPECT_GE(b.front_points, 19u);  // a quarter of the perimeter, 0.55, at 0.03
  EXPECT_GT(b.alpha_min, 0.25);
  EXPECT_GT(b.alpha_mean, 0.78);
}

TEST(CrackInsert, ThroughThicknessEdgeCrack) {
  const geometry::SurfaceMesh plate = samples::box_surface({2, 1, 0.5}, 20, 10, 5);
  const CrackSpec spec{"t", cracks::ThroughCrack{{0, 0.5, 0.25}, {0, 1, 0}, {1, 0, 0}, 0.4}, 0.025};
  const geometry::CrackedSurface cs = cracks::insert(plate, {spec}, {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 1u);
  const auto& f = cs.fronts[0].points;
  // 0.5 thick at 0.025: 20 edges, kept even by the crack's refinement.
  ASSERT_EQ(f.size(), 21u);
  for (std::size_t k = 0; k + 1 < f.size(); ++k)
    EXPECT_NEAR(geometry::distance(cs.surface.points[f[k]], cs.surface.points[f[k + 1]]), 0.025, 1e-12);
  for (geometry::Index v : f) {
    EXPECT_NEAR(cs.surface.points[v].x, 0.4, 1e-12);
    EXPECT_NEAR(cs.surface.points[v].y, 0.5, 1e-12);
  }
  EXPECT_EQ(std::min(cs.surface.points[f.front()].z, cs.surface.points[f.back()].z), 0.0);
  EXPECT_EQ(std::max(cs.surface.points[f.front()].z, cs.surface.points[f.back()].z), 0.5);
  const BrokenFigures b = expect_broken(plate, spec, 0.1);
  EXPECT_GT(b.alpha_min, 0.2);  // 0.42 measured
  EXPECT_GT(b.alpha_mean, 0.78);
}

TEST(CrackInsert, BadSurfaceBreakingCracksAreRefusedByName) {
  const geometry::SurfaceMesh plate = samples::box_surface({2, 1, 0.5}, 20, 10, 5);
  auto message = [](const geometry::SurfaceMesh& body, const CrackSpec& spec) {
    try {
      cracks::insert(body, {spec}, {0.3, 0.1});
    } catch (const geometry::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(plate, {"in", cracks::SemiEllipticalCrack{{1, 0.5, 0.25}, {1, 0, 0}, {0, 0, -1}, 0.1, 0.1}, 0.02}),
            "crack in: its front meets the body's surface at 0 points, not 2 (it lies inside the body: an embedded "
            "crack is a penny or an ellipse; a surface-breaking one has its centre on the surface)");
  EXPECT_EQ(message(plate, {"out", cracks::SemiEllipticalCrack{{1, 3, 0.25}, {1, 0, 0}, {0, 0, -1}, 0.1, 0.1}, 0.02}),
            "crack out: its front meets the body's surface at 0 points, not 2 (it lies outside the body)");
  EXPECT_EQ(message(plate, {"long", cracks::ThroughCrack{{0, 0.5, 0.25}, {0, 1, 0}, {1, 0, 0}, 3.0}, 0.05}),
            "crack long: its outline holds a whole loop of the body's section (it would cut the body apart or "
            "enclose a hole); make it smaller or move it");
  EXPECT_EQ(message(plate, {"deep", cracks::SemiEllipticalCrack{{1, 0.5, 0.5}, {1, 0, 0}, {0, 0, -1}, 0.6, 0.2}, 0.02})
                .rfind("crack deep: its front meets the body's surface at 4 points, not 2", 0),
            0u);
  const geometry::SurfaceMesh cylinder = samples::cylinder_surface({0, 0, 0}, {0, 0, 1}, 1.0, 4.0, 32);
  EXPECT_EQ(message(cylinder, {"round", cracks::SemiEllipticalCrack{{1, 0, 2}, {0, 0, 1}, {-1, 0, 0}, 0.2, 0.3}, 0.03}),
            "crack round: its mouth crosses the face \"face_0\", which is curved; cutting a mouth into a curved face "
            "needs the CAD model (a CAD file or a primitive)");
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
  // Meshed again over its mean plane: the border, 2.09 by 0.6 with four corners, at 0.05;
  // every point on the surface (the file's facets sag from the cylinder by 5e-4 at most).
  const auto& f = cs.fronts[0].points;
  const auto& P = cs.surface.points;
  EXPECT_EQ(f.size(), 2u * (42 + 12));
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double len = geometry::distance(P[f[k]], P[f[(k + 1) % f.size()]]);
    EXPECT_GT(len, 0.045);
    EXPECT_LT(len, 0.0505);
  }
  int corners = 0;
  for (geometry::Index v : f) corners += std::fabs(P[v].z - 2.0) > 0.3 - 1e-5 &&
                                         std::fabs(std::atan2(P[v].y - 2.0, P[v].x)) > M_PI / 6 - 1e-5;
  EXPECT_EQ(corners, 4);
  double longest = 0.0;
  for (std::size_t t = 0; t < cs.surface.triangles.size(); ++t) {
    if (cs.side[t] <= 0) continue;
    const auto& tri = cs.surface.triangles[t];
    for (int i = 0; i < 3; ++i) {
      const geometry::Vec3& p = P[tri[i]];
      const double r = std::hypot(p.x, p.y - 2.0);
      EXPECT_LE(r, 2.0 + 2e-6);  // the file has six decimals
      EXPECT_GE(r, 2.0 - 5e-4);
      longest = std::max(longest, geometry::distance(p, P[tri[(i + 1) % 3]]));
    }
  }
  EXPECT_GT(longest, 0.09);  // graded: growing from 0.05 at the front to 0.14 in the middle
  geometry::TetMesh mesh = volume::generate(cs);
  expect_opens(mesh, cs);
  improve_cracked(mesh, cs);
  expect_opens(mesh, cs);
  EXPECT_NEAR(geometry::quality_stats(mesh).volume, 64.0, 1e-11);
  EXPECT_GT(geometry::quality_stats(mesh).alpha_min, 0.1);
}

TEST(CrackInsert, CurvedSurfaceBreakingCrackFromAFile) {
  // Half of the surface sticks out of the plate's top face z = 1: a curved semi-elliptical
  // crack, depth 0.3, half length 0.4, read from a file.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "crackmesh_bent_crack.obj";
  geometry::write_surface(samples::bent_ellipse_crack(1.03, 0.3, 0.5, 1.0, 0.4, 0.3, 12, 96), file);
  const geometry::SurfaceMesh plate = samples::box_surface({2, 1, 1}, 20, 10, 10);
  const CrackSpec spec{"bent", cracks::SurfaceCrack{file.string()}, 0.03};
  const geometry::CrackedSurface cs = cracks::insert(plate, {spec}, {0.3, 0.1});
  ASSERT_EQ(cs.fronts.size(), 1u);
  EXPECT_FALSE(cs.fronts[0].closed);
  const auto& f = cs.fronts[0].points;
  const auto& P = cs.surface.points;
  auto on_surface = [](const geometry::Vec3& p) { return p.x - (1.03 + 0.3 * (p.y - 0.5) * (p.y - 0.5)); };
  // The front follows the lower half of the border (its chords sag by 1 - cos(pi / 96)).
  for (geometry::Index v : f) {
    const double u = (P[v].y - 0.5) / 0.4, w = (P[v].z - 1.0) / 0.3;
    EXPECT_NEAR(std::sqrt(u * u + w * w), 1.0, 1e-3);
    EXPECT_NEAR(on_surface(P[v]), 0.0, 1e-3);
    EXPECT_LE(P[v].z, 1.0);
  }
  EXPECT_EQ(P[f.front()].z, 1.0);
  EXPECT_EQ(P[f.back()].z, 1.0);
  EXPECT_NEAR(std::min(P[f.front()].y, P[f.back()].y), 0.1, 1e-3);
  EXPECT_NEAR(std::max(P[f.front()].y, P[f.back()].y), 0.9, 1e-3);
  // Every crack point lies on the surface; the mouth's on the top face.
  std::size_t mouth = 0;
  for (std::size_t t = 0; t < cs.surface.triangles.size(); ++t)
    if (cs.side[t] != 0)
      for (geometry::Index v : cs.surface.triangles[t]) {
        EXPECT_NEAR(on_surface(P[v]), 0.0, 2e-3) << "point " << v;
        EXPECT_LE(P[v].z, 1.0);
      }
  for (std::size_t v = 0; v < cs.twin.size(); ++v) mouth += cs.twin[v] != geometry::NO_INDEX && P[v].z == 1.0;
  EXPECT_GE(mouth, 2u * 10u);
  const BrokenFigures b = expect_broken(plate, spec, 0.1);
  std::filesystem::remove(file);
  // Half the border's perimeter (1.11) at 0.03: at least 37 front edges.
  EXPECT_GE(b.front_points, 38u);
  EXPECT_LE(b.front_points, 80u);
  EXPECT_GE(b.mouth_points, 10u);
  EXPECT_GT(b.alpha_min, 0.2);
  EXPECT_GT(b.alpha_mean, 0.78);
}

TEST(CrackInsert, SurfaceBreakingCrackSurfaceMustBeAHeightField) {
  // Bent so much that its sides turn about 83 degrees from its mean plane.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "crackmesh_steep_crack.obj";
  geometry::write_surface(samples::bent_ellipse_crack(1.0, 10.0, 0.5, 1.0, 0.4, 0.3, 12, 96), file);
  const geometry::SurfaceMesh plate = samples::box_surface({2, 1, 1}, 20, 10, 10);
  std::string message = "no error";
  try {
    cracks::insert(plate, {{"steep", cracks::SurfaceCrack{file.string()}, 0.03}}, {0.3, 0.1});
  } catch (const geometry::Error& e) {
    message = e.what();
  }
  std::filesystem::remove(file);
  EXPECT_EQ(message.rfind("crack steep: its surface is not a height field over its mean plane (triangle ", 0), 0u)
      << message;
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
