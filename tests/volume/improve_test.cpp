// Mesh improvement: quality regressions per input (Mesh improvement issue), with the
// invariants of validate after improvement and the boundary untouched.
#include "crackmesh/volume/improve.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "surfaces.h"
#include "test_support.h"

using namespace crackmesh;
using geometry::SurfaceMesh;

namespace {

struct Expect {
  double alpha_mean, alpha_min, dihedral_min;
};

// Tets below alpha 0.1 that have two boundary faces: the boundary triangles pin all four
// of their points (a flat wedge over a non-planar boundary quad), which no operation here
// can move. Returns how many such tets there are; fails the test on any other.
int count_pinned_slivers(const geometry::TetMesh& mesh) {
  std::set<std::array<geometry::Index, 3>> boundary;
  for (auto f : mesh.boundary) {
    std::sort(f.begin(), f.end());
    boundary.insert(f);
  }
  int pinned = 0;
  for (const auto& k : mesh.tets) {
    const auto& P = mesh.points;
    if (geometry::radius_ratio(P[k[0]], P[k[1]], P[k[2]], P[k[3]]) >= 0.1) continue;
    int on_boundary = 0;
    for (const auto& lf : geometry::TET_FACES) {
      std::array<geometry::Index, 3> f{k[lf[0]], k[lf[1]], k[lf[2]]};
      std::sort(f.begin(), f.end());
      on_boundary += boundary.count(f) ? 1 : 0;
    }
    EXPECT_GE(on_boundary, 2) << "a sliver that the boundary does not pin";
    ++pinned;
  }
  return pinned;
}

volume::ImproveStats improve_and_check(const char* name, const SurfaceMesh& s, const Expect& e,
                                       int pinned_allowed = 0) {
  geometry::TetMesh mesh = volume::generate(s);
  const auto before = geometry::quality_stats(mesh);
  volume::ImproveStats stats;
  volume::improve(mesh, {}, &stats);
  const auto r = volume::validate(mesh, s);
  EXPECT_TRUE(r.ok()) << name << ": " << r.describe();
  EXPECT_EQ(mesh.boundary, s.triangles) << name;
  const auto q = geometry::quality_stats(mesh);
  EXPECT_GE(q.alpha_mean, e.alpha_mean) << name;
  if (pinned_allowed == 0) {
    EXPECT_EQ(q.alpha_below_01, 0) << name;
    EXPECT_GE(q.alpha_min, e.alpha_min) << name;
    EXPECT_GE(q.dihedral_min, e.dihedral_min) << name;
  } else {
    EXPECT_LE(count_pinned_slivers(mesh), pinned_allowed) << name;
  }
  EXPECT_GE(q.alpha_mean, before.alpha_mean) << name;
  if (before.alpha_below_01 > 0) {
    EXPECT_GT(stats.smoothing_moves + stats.edge_removals, 0) << name;
  }
  return stats;
}

}  // namespace

TEST(Improve, ProceduralInputs) {
  improve_and_check("sphere", samples::sphere_surface({0, 0, 0}, 1.0, 3), {0.80, 0.3, 12.0});
  // The procedural torus's quads are twisted; a wedge over one of them stays (see above).
  improve_and_check("torus", samples::torus_surface(1.0, 0.35, 32, 14), {0.72, 0.2, 10.0}, 2);
  SurfaceMesh cube_void = samples::box_surface({1, 1, 1}, 6, 6, 6);
  SurfaceMesh c = samples::cylinder_surface({0.3, 0.25, 0.3}, {0.4, 0.5, 0.4}, 0.12, 0.55, 18);
  samples::flip(c);
  samples::append(cube_void, c, 6);
  improve_and_check("cube_void", cube_void, {0.75, 0.15, 8.0});
  improve_and_check("plate", samples::box_surface({20, 20, 1}, 40, 40, 2), {0.70, 0.15, 8.0});
}

TEST(Improve, KeepsRegionsAndNeverMixesThem) {
  SurfaceMesh s = samples::box_surface({1, 1, 1}, 4, 4, 4);
  samples::append(s, samples::sphere_surface({2.5, 0.5, 0.5}, 0.6, 2), 6);
  geometry::TetMesh mesh = volume::generate(s);
  volume::improve(mesh);
  EXPECT_TRUE(volume::validate(mesh, s).ok());
  geometry::Index box_region = -1, sphere_region = -1;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const bool in_box = mesh.points[mesh.tets[t][0]].x < 1.25;
    geometry::Index& expected = in_box ? box_region : sphere_region;
    if (expected < 0) expected = mesh.region[t];
    EXPECT_EQ(mesh.region[t], expected);
  }
  EXPECT_NE(box_region, sphere_region);
}

TEST(Improve, Deterministic) {
  const SurfaceMesh s = samples::sphere_surface({0, 0, 0}, 1.0, 2);
  geometry::TetMesh a = volume::generate(s), b = volume::generate(s);
  volume::improve(a);
  volume::improve(b);
  EXPECT_EQ(a.tets, b.tets);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(geometry::Vec3)), 0);
}

// The targets of the Mesh improvement issue on the benchmark surfaces (small size):
// no tet below alpha 0.1, alpha mean >= 0.80 and min dihedral >= 12 degrees (the box
// graded 100:1, whose boundary triangles limit it, is held to alpha mean 0.79), and no
// tet below alpha 0.2.
TEST(Improve, BenchmarkCorpusSmall) {
  const auto dir = test::small_corpus();
  if (!dir) GTEST_SKIP() << "make_corpus.py did not run (no ../shared, or gmsh's python module missing)";
  volume::ImproveStats all;
  for (const char* name : {"sphere", "torus", "cube_void", "bracket", "plate", "graded"}) {
    const SurfaceMesh s = geometry::read_surface(*dir / (std::string(name) + "_s.off"));
    const bool graded = std::string(name) == "graded";
    const volume::ImproveStats stats = improve_and_check(name, s, {graded ? 0.79 : 0.80, 0.2, 12.0});
    all.face_removals += stats.face_removals;
    all.front_refill_attempts += stats.front_refill_attempts;
  }
  // Every operation is exercised on these (and validate above passed after each).
  EXPECT_GT(all.face_removals, 0);
  EXPECT_GT(all.front_refill_attempts, 0);
}

// Multi-face removal: a flat pentagonal bipyramid tiled as a fan of three faces between
// its apexes (six flat tets) has only one good tiling, the five tets around the axis;
// the apexes and the ring are all boundary points, so only a topological change helps,
// and with edge removal off, only multi-face removal makes it in one step.
TEST(Improve, MultiFaceRemovalRetilesAFlatBipyramid) {
  geometry::TetMesh mesh;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 5; ++k) mesh.points.push_back({std::cos(2 * pi * k / 5), std::sin(2 * pi * k / 5), 0.0});
  const geometry::Index d = 5, e = 6;
  mesh.points.push_back({0.0, 0.0, -0.45});
  mesh.points.push_back({0.0, 0.0, 0.45});
  // Fan faces (0, k, k + 1), counter-clockwise seen from e: tets (0, k, k + 1, e) and
  // (0, k + 1, k, d) are positive.
  for (geometry::Index k = 1; k <= 3; ++k) {
    mesh.tets.push_back({0, k, k + 1, e});
    mesh.tets.push_back({0, k + 1, k, d});
  }
  for (geometry::Index k = 0; k < 5; ++k) {
    const geometry::Index n = (k + 1) % 5;
    mesh.boundary.push_back({k, n, e});
    mesh.boundary.push_back({n, k, d});
  }
  mesh.region.assign(mesh.tets.size(), 0);
  mesh.boundary_patch.assign(mesh.boundary.size(), 0);
  SurfaceMesh s;
  s.points = mesh.points;
  s.triangles = mesh.boundary;
  ASSERT_TRUE(volume::validate(mesh, s).ok()) << volume::validate(mesh, s).describe();
  const double before = geometry::quality_stats(mesh).alpha_min;

  volume::ImproveStats stats;
  volume::ImproveParams params;
  params.edge_removal = false;  // a sequence of edge removals can reach the same tiling
  volume::improve(mesh, params, &stats);
  const auto r = volume::validate(mesh, s);
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(stats.face_removals, 1);
  EXPECT_EQ(stats.face_flips, 0);
  ASSERT_EQ(mesh.tets.size(), 5u);
  for (const auto& k : mesh.tets) {
    EXPECT_TRUE(std::count(k.begin(), k.end(), d) == 1 && std::count(k.begin(), k.end(), e) == 1)
        << "a tet off the axis";
  }
  EXPECT_GT(geometry::quality_stats(mesh).alpha_min, before + 0.2);
}

// Tets left below alpha 0.1 are reported with the boundary triangle that limits them.
TEST(Improve, BadTetsNameTheBoundaryTriangleThatLimitsThem) {
  geometry::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.45, 0.5, 0.01}};
  mesh.tets = {{0, 1, 2, 3}};
  for (const auto& f : geometry::TET_FACES) mesh.boundary.push_back({f[0], f[1], f[2]});
  mesh.boundary_patch = {0, 1, 2, 3};
  // The face with the smallest angle, computed here independently.
  auto smallest_angle = [&](const geometry::Triangle& t) {
    double best = 180.0;
    for (int i = 0; i < 3; ++i) {
      const auto u = mesh.points[t[(i + 1) % 3]] - mesh.points[t[i]],
                 v = mesh.points[t[(i + 2) % 3]] - mesh.points[t[i]];
      best = std::min(best, std::acos(geometry::dot(u, v) / (geometry::norm(u) * geometry::norm(v))) * 180.0 / M_PI);
    }
    return best;
  };
  geometry::Index worst = 0;
  for (geometry::Index b = 1; b < 4; ++b)
    if (smallest_angle(mesh.boundary[b]) < smallest_angle(mesh.boundary[worst])) worst = b;
  std::size_t count = 0;
  const auto bad = volume::bad_tets(mesh, 0.1, 10, &count);
  ASSERT_EQ(count, 1u);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].tet, 0);
  EXPECT_LT(bad[0].alpha, 0.1);
  EXPECT_TRUE(bad[0].fixed);
  EXPECT_EQ(bad[0].boundary_triangle, worst);
  EXPECT_EQ(bad[0].patch, worst);
  EXPECT_NEAR(bad[0].triangle_min_angle, smallest_angle(mesh.boundary[worst]), 1e-9);
  // A regular tet is not reported.
  mesh.points[2] = {0.5, std::sqrt(3.0) / 2, 0};
  mesh.points[3] = {0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3)};
  EXPECT_TRUE(volume::bad_tets(mesh, 0.1, 10, &count).empty());
  EXPECT_EQ(count, 0u);
}

// A tet on a knife edge (two boundary faces meeting at 1.1 degrees) is reported with that
// edge's angle inside the solid and the two patches; the tets of a sheet thinner than its
// triangles, which touch no sharp edge, with the two sides that face each other across it.
TEST(Improve, BadTetsNameTheSharpEdgeOrSheetThatPinsThem) {
  geometry::TetMesh wedge;
  wedge.points = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5}, {1, 0.02, 0.5}};
  wedge.tets = {{0, 1, 2, 3}};
  if (geometry::signed_volume(wedge.points[0], wedge.points[1], wedge.points[2], wedge.points[3]) < 0)
    wedge.tets[0] = {0, 1, 3, 2};
  for (const auto& f : geometry::TET_FACES)
    wedge.boundary.push_back({wedge.tets[0][f[0]], wedge.tets[0][f[1]], wedge.tets[0][f[2]]});
  wedge.boundary_patch = {0, 1, 2, 3};
  // The dihedral angle at edge (0, 1), computed here: the planes of (0, 1, 2) and (0, 1, 3)
  // both hold the z axis; their other directions are (1, 0) and (1, 0.02) in x, y.
  const double dihedral = std::atan2(0.02, 1.0) * 180.0 / M_PI;
  auto bad = volume::bad_tets(wedge, 0.1, 10);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_TRUE(bad[0].sharp_edge_on_tet);
  EXPECT_NEAR(bad[0].sharp_edge_angle, dihedral, 1e-9);
  // The two faces on edge (0, 1): those opposite points 2 and 3.
  std::set<geometry::Index> patches, expected;
  for (int s = 0; s < 2; ++s) patches.insert(bad[0].sharp_edge_patches[s]);
  for (geometry::Index b = 0; b < 4; ++b) {
    const auto& f = wedge.boundary[b];
    if (std::count(f.begin(), f.end(), 0) && std::count(f.begin(), f.end(), 1)) expected.insert(b);
  }
  EXPECT_EQ(patches, expected);

  // A prism 0.01 high over a right triangle of side 1, as three tets: every boundary edge
  // meets at 45 degrees or more, but the bottom and the top face each other across it.
  geometry::TetMesh sheet;
  const double h = 0.01;
  sheet.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, h}, {1, 0, h}, {0, 1, h}};
  sheet.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}};
  for (auto& k : sheet.tets)
    if (geometry::signed_volume(sheet.points[k[0]], sheet.points[k[1]], sheet.points[k[2]], sheet.points[k[3]]) < 0)
      std::swap(k[2], k[3]);
  // Outward: the bottom, the top, the sides y = 0, x = 0 and x + y = 1 (split as the tets are).
  sheet.boundary = {{0, 2, 1}, {3, 4, 5}, {0, 1, 3}, {1, 4, 3}, {0, 3, 2}, {2, 3, 5}, {1, 2, 4}, {2, 5, 4}};
  sheet.boundary_patch = {10, 11, 12, 12, 13, 13, 14, 14};
  std::size_t count = 0;
  bad = volume::bad_tets(sheet, 0.1, 10, &count);
  ASSERT_EQ(count, 3u);
  for (const volume::BadTet& b : bad) {
    EXPECT_TRUE(b.fixed);
    EXPECT_FALSE(b.sharp_edge_on_tet);
    EXPECT_GT(b.sharp_edge_angle, 0.0);
    EXPECT_LT(b.sharp_edge_angle, 1e-6);
    EXPECT_EQ(std::min(b.sharp_edge_patches[0], b.sharp_edge_patches[1]), 10);
    EXPECT_EQ(std::max(b.sharp_edge_patches[0], b.sharp_edge_patches[1]), 11);
  }
}

// A flat tet split into four by an inner point: no place of the point makes its four tets
// as good as the one tet without it, so the point goes (edge contraction onto a corner).
// Without point removal, the four stay.
TEST(Improve, PointRemovalContractsAPointNoMoveCanPlace) {
  geometry::TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0.5, std::sqrt(3.0) / 6, 0.25}, {0.5, 0.3, 0.08}};
  const geometry::Index p = 4;
  // The tet (0, 1, 2, 3) is positive, and so is each of the four with p in place of a
  // corner (p is inside).
  for (int corner = 0; corner < 4; ++corner) {
    geometry::Tet k{0, 1, 2, 3};
    k[corner] = p;
    mesh.tets.push_back(k);
  }
  mesh.region.assign(4, 0);
  // The boundary: the four faces of (0, 1, 2, 3), wound outward.
  mesh.boundary = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  mesh.boundary_patch = {0, 1, 2, 3};
  const double whole = geometry::radius_ratio(mesh.points[0], mesh.points[1], mesh.points[2], mesh.points[3]);

  geometry::TetMesh kept = mesh;
  volume::ImproveParams no_removal;
  no_removal.point_removal = false;
  volume::ImproveStats kept_stats;
  volume::improve(kept, no_removal, &kept_stats);
  EXPECT_EQ(kept_stats.point_removals, 0);
  EXPECT_EQ(kept.nb_tets(), 4);

  volume::ImproveStats stats;
  volume::improve(mesh, {}, &stats);
  EXPECT_EQ(stats.point_removals, 1);
  ASSERT_EQ(mesh.nb_tets(), 1);
  EXPECT_EQ(mesh.nb_points(), 4);
  const auto& k = mesh.tets[0];
  EXPECT_NEAR(geometry::radius_ratio(mesh.points[k[0]], mesh.points[k[1]], mesh.points[k[2]], mesh.points[k[3]]), whole,
              1e-12);
  EXPECT_GT(geometry::orient3d(mesh.points[k[0]], mesh.points[k[1]], mesh.points[k[2]], mesh.points[k[3]]), 0);
  EXPECT_EQ(mesh.boundary.size(), 4u);
}
