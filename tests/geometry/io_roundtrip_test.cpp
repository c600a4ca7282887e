// Every format round-trips: what is written reads back identical (points bit for bit,
// ids, patches, regions, names where the format stores them).
#include <gtest/gtest.h>

#include <map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "structured_box.h"
#include "test_support.h"

using namespace crackmesh::geometry;
using crackmesh::test::TempDir;

namespace {

TetMesh jittered_box() {
  crackmesh::samples::BoxParams p;
  p.nx = 4;
  p.ny = 3;
  p.nz = 2;
  p.size = {2.0, 1.5, 1.0};
  p.jitter = 0.12;
  TetMesh m = crackmesh::samples::structured_box(p);
  // Two regions, interleaved runs, and some names.
  for (std::size_t t = 0; t < m.tets.size(); ++t) m.region[t] = (t / 7) % 2;
  m.patch_names = {{0, "x_min"}, {5, "z_max"}};
  m.region_names = {{1, "inclusion"}};
  // Polylines (crack fronts): a closed one and an open one, through boundary points.
  m.lines = {{"front_a", {m.boundary[0][0], m.boundary[0][1], m.boundary[0][2], m.boundary[3][1]}, true},
             {"front_b", {m.boundary[5][2], m.boundary[7][0], m.boundary[9][1]}, false}};
  return m;
}

// The boundary surface with points renumbered by first use: the form STL reads back in.
SurfaceMesh compact_surface(const TetMesh& m) {
  SurfaceMesh s;
  std::map<Index, Index> ids;
  for (std::size_t t = 0; t < m.boundary.size(); ++t) {
    Triangle f;
    for (int k = 0; k < 3; ++k) {
      const auto [it, inserted] = ids.try_emplace(m.boundary[t][k], s.nb_points());
      if (inserted) s.points.push_back(m.points[m.boundary[t][k]]);
      f[k] = it->second;
    }
    s.triangles.push_back(f);
    s.patch.push_back(m.boundary_patch[t]);
  }
  return s;
}

void expect_same_volume(const TetMesh& a, const TetMesh& b, bool exact_boundary_order) {
  EXPECT_TRUE(crackmesh::test::same_points(a.points, b.points));
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.region, b.region);
  if (exact_boundary_order) {
    EXPECT_EQ(a.boundary, b.boundary);
    EXPECT_EQ(a.boundary_patch, b.boundary_patch);
  } else {
    EXPECT_EQ(crackmesh::test::canonical_boundary(a), crackmesh::test::canonical_boundary(b));
  }
}

}  // namespace

TEST(VolumeRoundTrip, Msh) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_msh(m, dir / "box.msh");
  const TetMesh r = read_volume(dir / "box.msh");
  expect_same_volume(m, r, true);
  EXPECT_EQ(r.patch_names, m.patch_names);
  EXPECT_EQ(r.region_names, m.region_names);
  EXPECT_EQ(r.lines, m.lines);
}

TEST(VolumeRoundTrip, Vtu) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_vtu(m, dir / "box.vtu");
  expect_same_volume(m, read_volume(dir / "box.vtu"), true);
}

TEST(VolumeRoundTrip, Inp) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_inp(m, dir / "box.inp");
  const TetMesh r = read_volume(dir / "box.inp");
  expect_same_volume(m, r, false);
  EXPECT_EQ(r.patch_names, m.patch_names);
  EXPECT_EQ(r.region_names, m.region_names);
  EXPECT_EQ(r.lines, m.lines);
}

TEST(VolumeRoundTrip, Medit) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_medit_volume(m, dir / "box.mesh");
  expect_same_volume(m, read_volume(dir / "box.mesh"), true);
}

TEST(VolumeRoundTrip, WriteReadWriteIsByteIdentical) {
  TempDir dir;
  const TetMesh m = jittered_box();
  for (const std::string ext : {".msh", ".vtu", ".inp", ".mesh"}) {
    write_volume(m, dir / ("a" + ext));
    write_volume(read_volume(dir / ("a" + ext)), dir / ("b" + ext));
    EXPECT_EQ(crackmesh::test::read_text(dir / ("a" + ext)), crackmesh::test::read_text(dir / ("b" + ext))) << ext;
  }
}

TEST(SurfaceRoundTrip, ObjOffMeditKeepEverything) {
  TempDir dir;
  const TetMesh m = jittered_box();
  SurfaceMesh s = crackmesh::samples::boundary_surface(m);
  s.patch_names = {{2, "y_min"}};
  for (const std::string ext : {".obj", ".mesh"}) {
    write_surface(s, dir / ("s" + ext));
    const SurfaceMesh r = read_surface(dir / ("s" + ext));
    EXPECT_TRUE(crackmesh::test::same_points(s.points, r.points)) << ext;
    EXPECT_EQ(s.triangles, r.triangles) << ext;
    EXPECT_EQ(s.patch, r.patch) << ext;
  }
  EXPECT_EQ(read_surface(dir / "s.obj").patch_names, s.patch_names);
  write_surface(s, dir / "s.off");
  const SurfaceMesh off = read_surface(dir / "s.off");
  EXPECT_TRUE(crackmesh::test::same_points(s.points, off.points));
  EXPECT_EQ(s.triangles, off.triangles);
  EXPECT_EQ(off.patch, std::vector<Index>(s.triangles.size(), 0));  // OFF has no patches
}

TEST(SurfaceRoundTrip, AsciiStlWeldsAndKeepsPatches) {
  TempDir dir;
  const SurfaceMesh s = compact_surface(jittered_box());
  write_stl(s, dir / "s.stl", StlEncoding::Ascii);
  const SurfaceMesh r = read_surface(dir / "s.stl");
  EXPECT_TRUE(crackmesh::test::same_points(s.points, r.points));
  EXPECT_EQ(s.triangles, r.triangles);
  EXPECT_EQ(s.patch, r.patch);
}

TEST(SurfaceRoundTrip, BinaryStlWithFloatCoordinates) {
  TempDir dir;
  crackmesh::samples::BoxParams p;  // no jitter: coordinates are multiples of 1/4, exact in float
  const SurfaceMesh s = compact_surface(crackmesh::samples::structured_box(p));
  write_stl(s, dir / "s.stl", StlEncoding::Binary);
  const SurfaceMesh r = read_surface(dir / "s.stl");
  EXPECT_EQ(crackmesh::test::read_text(dir / "s.stl").size(), 84u + 50u * s.triangles.size());
  EXPECT_TRUE(crackmesh::test::same_points(s.points, r.points));
  EXPECT_EQ(s.triangles, r.triangles);
  EXPECT_EQ(s.patch, r.patch);
}

TEST(SurfaceRoundTrip, StlNeverMergesMoreThanExactlyEqualPoints) {
  TempDir dir;
  SurfaceMesh s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-300, 0, 0}, {1, 1e-16, 0}, {0, 1, 1e-300}};
  s.triangles = {{0, 1, 2}, {3, 4, 5}};
  s.patch = {0, 0};
  write_stl(s, dir / "s.stl", StlEncoding::Ascii);
  EXPECT_EQ(read_surface(dir / "s.stl").nb_points(), 6);
  s.points[3] = {-0.0, 0, 0};  // -0 equals +0: welded
  write_stl(s, dir / "s.stl", StlEncoding::Ascii);
  EXPECT_EQ(read_surface(dir / "s.stl").nb_points(), 5);
}

TEST(Writers, FailedWriteLeavesNoFile) {
  TempDir dir;
  const TetMesh m = jittered_box();
  TetMesh broken = m;
  broken.boundary[3] = {broken.boundary[3][0], broken.boundary[3][2], broken.boundary[3][1]};  // inward
  EXPECT_THROW(write_inp(broken, dir / "x.inp"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.inp"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // no temporary left either
  EXPECT_THROW(write_msh(m, dir / "missing_dir" / "x.msh"), Error);
  EXPECT_THROW(write_volume(m, dir / "x.xyz"), Error);
}
