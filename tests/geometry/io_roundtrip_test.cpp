// Every format round-trips: what is written reads back identical (points bit for bit,
// ids, patches, regions, names where the format stores them).
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quadratic.h"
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
  // The tets touching each line are a volume physical group of their own too.
  const std::string text = crackmesh::test::read_text(dir / "box.msh");
  EXPECT_NE(text.find("\"front_a_elements\""), std::string::npos);
  EXPECT_NE(text.find("\"front_b_elements\""), std::string::npos);
}

TEST(VolumeRoundTrip, Vtu) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_vtu(m, dir / "box.vtu");
  expect_same_volume(m, read_volume(dir / "box.vtu"), true);
  // The fronts as point and cell data.
  const std::string text = crackmesh::test::read_text(dir / "box.vtu");
  const std::size_t first = text.find("Name=\"front\"");
  ASSERT_NE(first, std::string::npos);
  EXPECT_NE(text.find("Name=\"front\"", first + 1), std::string::npos);
  EXPECT_LT(text.find("<PointData>"), first);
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
  // One *ELEMENT block per region, though the regions' tets are interleaved.
  const std::string text = crackmesh::test::read_text(dir / "box.inp");
  std::size_t blocks = 0;
  for (std::size_t at = text.find("*ELEMENT,"); at != std::string::npos; at = text.find("*ELEMENT,", at + 1)) ++blocks;
  EXPECT_EQ(blocks, 2u);
}

TEST(VolumeRoundTrip, Medit) {
  TempDir dir;
  const TetMesh m = jittered_box();
  write_medit_volume(m, dir / "box.mesh");
  expect_same_volume(m, read_volume(dir / "box.mesh"), true);
}

TEST(VolumeRoundTrip, WriteReadWriteIsByteIdentical) {
  TempDir dir;
  for (const std::string ext : {".msh", ".vtu", ".inp", ".mesh"}) {
    TetMesh m = jittered_box();
    if (ext == ".vtu") m.lines.clear();  // .vtu writes fronts as data but cannot give the lines back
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

namespace {

// The box made quadratic, quarter points at a few boundary points.
TetMesh quadratic_box(QuadraticStats* stats = nullptr) {
  TetMesh m = jittered_box();
  QuadraticParams q;
  q.quarter_point_at = {m.boundary[0][0], m.boundary[3][1]};
  const QuadraticStats s = make_quadratic(m, q);
  if (stats) *stats = s;
  return m;
}

}  // namespace

TEST(Quadratic, OnePointPerEdgeQuarterPointsAtTheFront) {
  TetMesh linear = jittered_box();
  std::set<std::pair<Index, Index>> edges;
  for (const Tet& t : linear.tets)
    for (const auto& e : TET_EDGES) edges.insert(std::minmax(t[e[0]], t[e[1]]));
  QuadraticStats s;
  const TetMesh m = quadratic_box(&s);
  EXPECT_EQ(s.edge_points, static_cast<std::int64_t>(edges.size()));
  EXPECT_EQ(m.nb_points(), linear.nb_points() + static_cast<Index>(edges.size()));
  ASSERT_EQ(m.edge_points.size(), m.tets.size());
  ASSERT_EQ(m.boundary_edge_points.size(), m.boundary.size());
  const std::set<Index> front = {linear.boundary[0][0], linear.boundary[3][1]};
  std::int64_t quarter = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    for (int e = 0; e < 6; ++e) {
      const Index a = m.tets[t][TET_EDGES[e][0]], b = m.tets[t][TET_EDGES[e][1]];
      const Vec3 p = m.points[m.edge_points[t][e]];
      if (front.count(a) != front.count(b)) {
        const Vec3 tip = front.count(a) ? m.points[a] : m.points[b], other = front.count(a) ? m.points[b] : m.points[a];
        EXPECT_NEAR(distance(p, tip), 0.25 * distance(tip, other), 1e-12);
        ++quarter;
      } else {
        EXPECT_NEAR(distance(p, 0.5 * (m.points[a] + m.points[b])), 0.0, 1e-12);
      }
    }
    // Positive everywhere but at a crack-tip corner.
    EXPECT_GT(quadratic_jacobian(m, static_cast<Index>(t), 0.25, 0.25, 0.25), 0.0);
  }
  EXPECT_GT(quarter, 0);
  // The triangles' edge points are their tets'.
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    for (int i = 0; i < 3; ++i) {
      const Vec3 mid = 0.5 * (m.points[m.boundary[b][i]] + m.points[m.boundary[b][(i + 1) % 3]]);
      const Vec3 p = m.points[m.boundary_edge_points[b][i]];
      EXPECT_LT(distance(p, mid), 0.26 * distance(m.points[m.boundary[b][i]], m.points[m.boundary[b][(i + 1) % 3]]));
    }
  TetMesh again = m;
  EXPECT_THROW(make_quadratic(again), Error);
}

TEST(Quadratic, RoundTripsThroughMshVtuInp) {
  TempDir dir;
  for (const std::string ext : {".msh", ".vtu", ".inp"}) {
    SCOPED_TRACE(ext);
    TetMesh m = quadratic_box();
    if (ext == ".vtu") m.lines.clear();  // .vtu cannot give the lines back
    write_volume(m, dir / ("q" + ext));
    const TetMesh r = read_volume(dir / ("q" + ext));
    expect_same_volume(m, r, ext != ".inp");
    EXPECT_EQ(r.edge_points, m.edge_points);
    if (ext != ".inp") {
      EXPECT_EQ(r.boundary_edge_points, m.boundary_edge_points);
    }
    write_volume(r, dir / ("r" + ext));
    EXPECT_EQ(crackmesh::test::read_text(dir / ("q" + ext)), crackmesh::test::read_text(dir / ("r" + ext)));
  }
  // .mesh holds linear tets only: refused, nothing written.
  EXPECT_THROW(write_volume(quadratic_box(), dir / "q.mesh"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.mesh"));
}

TEST(Writers, InpCoordinatesFitCalculiXFields) {
  TempDir dir;
  TetMesh m = jittered_box();
  m.points[0].x = -1.4241161394862395e-14;  // 23 characters in its shortest exact form
  write_inp(m, dir / "a.inp");
  const std::string text = crackmesh::test::read_text(dir / "a.inp");
  const std::size_t at = text.find("\n1, ");
  ASSERT_NE(at, std::string::npos);
  const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  std::size_t start = 0;
  while (start < line.size()) {
    const std::size_t comma = line.find(',', start);
    const std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    EXPECT_LE(field.size(), 21u) << field;  // a leading space and 20 characters
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  EXPECT_NEAR(read_inp(dir / "a.inp").points[0].x, -1.4241161394862395e-14, 1e-27);
}
