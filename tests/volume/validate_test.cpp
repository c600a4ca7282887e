#include "crackmesh/volume/validate.h"

#include <gtest/gtest.h>

#include "structured_box.h"

using namespace crackmesh;
using geometry::TetMesh;

namespace {
TetMesh box() {
  samples::BoxParams p;
  p.nx = 3;
  p.ny = 2;
  p.nz = 2;
  p.jitter = 0.1;
  return samples::structured_box(p);
}
bool mentions(const volume::ValidationReport& r, const std::string& text) {
  return r.describe(100).find(text) != std::string::npos;
}
}  // namespace

TEST(Validate, StructuredBoxIsValid) {
  const TetMesh m = box();
  const auto r = volume::validate(m, samples::boundary_surface(m));
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.tets, 72);
  EXPECT_NEAR(r.tet_volume, 1.0, 1e-12);
  EXPECT_LE(r.relative_volume_error, 1e-12);
  EXPECT_TRUE(volume::validate(m).ok());
}

TEST(Validate, InvertedTet) {
  TetMesh m = box();
  std::swap(m.tets[10][0], m.tets[10][1]);
  const auto r = volume::validate(m);
  EXPECT_EQ(r.inverted_tets, 1);
  EXPECT_TRUE(mentions(r, "tet 10 ")) << r.describe();
}

TEST(Validate, MissingTetLeavesAHole) {
  TetMesh m = box();
  m.tets.erase(m.tets.begin() + 30);
  m.region.pop_back();
  const auto r = volume::validate(m);
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.extra_boundary + r.missing_boundary, 0);
  EXPECT_TRUE(mentions(r, "differs from the enclosed volume"));
}

TEST(Validate, DuplicatedTetOverlaps) {
  TetMesh m = box();
  m.tets.push_back(m.tets[20]);
  m.region.push_back(0);
  const auto r = volume::validate(m);
  EXPECT_GT(r.bad_faces, 0);
  EXPECT_TRUE(mentions(r, "same direction (overlapping tets)")) << r.describe();
}

TEST(Validate, BoundaryMustBeExactlyTheInput) {
  TetMesh m = box();
  auto s = samples::boundary_surface(m);
  s.points[0].x += 1e-12;  // the mesh moved an input point
  auto r = volume::validate(m, s);
  EXPECT_EQ(r.moved_points, 1);
  s = samples::boundary_surface(m);
  std::swap(s.triangles[4][0], s.triangles[4][1]);  // opposite winding
  r = volume::validate(m, s);
  EXPECT_EQ(r.missing_boundary, 1);
  EXPECT_TRUE(mentions(r, "boundary triangle 4 ")) << r.describe();
}

TEST(Validate, OrphanPointAndBadIds) {
  TetMesh m = box();
  m.points.push_back({0.5, 0.5, 0.5});
  auto r = volume::validate(m);
  EXPECT_EQ(r.orphan_points, 1);
  m = box();
  m.tets[0][3] = m.nb_points() + 5;
  r = volume::validate(m);
  EXPECT_EQ(r.bad_ids, 1);
}
