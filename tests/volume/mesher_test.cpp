// The advancing-front mesher on the inputs of the Volume mesher issue (small sizes):
// every mesh passes validate (exact boundary conformity, orientation, face pairing,
// volume), regions are counted, runs are deterministic, bad boundaries are refused.
#include "crackmesh/volume/mesher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/surface_check.h"
#include "crackmesh/volume/size_field.h"
#include "crackmesh/volume/validate.h"
#include "surfaces.h"
#include "test_support.h"

using namespace crackmesh;
using geometry::SurfaceMesh;

namespace {

struct Case {
  const char* name;
  SurfaceMesh (*make)();
  int regions;
};

SurfaceMesh cube_void() {
  SurfaceMesh s = samples::box_surface({1, 1, 1}, 6, 6, 6);
  SurfaceMesh c = samples::cylinder_surface({0.3, 0.25, 0.3}, {0.4, 0.5, 0.4}, 0.12, 0.55, 18);
  samples::flip(c);
  samples::append(s, c, 6);
  return s;
}
SurfaceMesh hollow_sphere() {
  SurfaceMesh s = samples::sphere_surface({0, 0, 0}, 1.0, 3);
  SurfaceMesh inner = samples::sphere_surface({0, 0, 0}, 0.5, 2);
  samples::flip(inner);
  samples::append(s, inner, 1);
  return s;
}
SurfaceMesh two_bodies() {
  SurfaceMesh s = samples::box_surface({1, 1, 1}, 4, 4, 4);
  SurfaceMesh b = samples::sphere_surface({2.5, 0.5, 0.5}, 0.6, 2);
  samples::append(s, b, 6);
  return s;
}

const Case CASES[] = {
    {"sphere",
     [] {
       return samples::sphere_surface({0, 0, 0}, 1.0, 3);
     },
     1},
    {"torus", [] { return samples::torus_surface(1.0, 0.35, 32, 14); }, 1},
    {"cube_with_inclined_cylindrical_void", cube_void, 1},
    {"hollow_sphere", hollow_sphere, 1},
    {"two_disjoint_bodies", two_bodies, 2},
    {"thin_plate_20_to_1",
     [] {
       return samples::box_surface({20, 20, 1}, 40, 40, 2);
     },
     1},
    {"box_graded_100_to_1",
     [] {
       return samples::box_surface({1, 1, 1}, 10, 10, 10, 100.0);
     },
     1},
    {"coarse_cube",
     [] {
       return samples::box_surface({1, 1, 1}, 3, 3, 3);
     },
     1},
};

class MeshEveryInput : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(MeshEveryInput, MeshesAndValidates) {
  const Case& c = GetParam();
  const SurfaceMesh s = c.make();
  ASSERT_EQ(volume::check_boundary(s), "");
  volume::MesherStats stats;
  const geometry::TetMesh mesh = volume::generate(s, {}, &stats);
  const volume::ValidationReport r = volume::validate(mesh, s);
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_LE(r.relative_volume_error, 1e-9);
  EXPECT_EQ(stats.tets, mesh.nb_tets());
  EXPECT_GT(mesh.nb_tets(), s.nb_triangles() / 2);
  EXPECT_EQ(*std::max_element(mesh.region.begin(), mesh.region.end()) + 1, c.regions);
  EXPECT_EQ(mesh.boundary, s.triangles);
  EXPECT_EQ(mesh.boundary_patch, s.patch);
  EXPECT_EQ(stats.geometry_tets + stats.topology_tets + stats.backtracking_tets - stats.deleted_tets, stats.tets);
}

INSTANTIATE_TEST_SUITE_P(Inputs, MeshEveryInput, ::testing::ValuesIn(CASES),
                         [](const auto& info) { return std::string(info.param.name); });

namespace {
// Two unit boxes of an assembly: B is A moved by `shift`, and the points they have in
// common are shared. With a face in contact (shift along one axis), B's face there is A's,
// reversed: the interface comes twice, once in each solid's shell.
SurfaceMesh touching_boxes(const geometry::Vec3& shift) {
  SurfaceMesh a = samples::box_surface({1, 1, 1}, 4, 4, 4);
  const SurfaceMesh b = samples::box_surface({1, 1, 1}, 4, 4, 4);
  std::map<std::array<double, 3>, geometry::Index> at;
  for (geometry::Index v = 0; v < a.nb_points(); ++v) at[{a.points[v].x, a.points[v].y, a.points[v].z}] = v;
  std::vector<geometry::Index> id(b.nb_points());
  for (geometry::Index v = 0; v < b.nb_points(); ++v) {
    const geometry::Vec3 p = b.points[v] + shift;
    const auto it = at.find({p.x, p.y, p.z});
    if (it != at.end()) {
      id[v] = it->second;
    } else {
      id[v] = a.nb_points();
      a.points.push_back(p);
    }
  }
  const bool face_contact = (shift.x != 0) + (shift.y != 0) + (shift.z != 0) == 1;
  const int contact_patch = shift.x > 0 ? 0 : (shift.y > 0 ? 2 : 4);  // B's face on A's
  const std::size_t na = a.triangles.size();
  for (std::size_t t = 0; t < b.triangles.size(); ++t) {
    if (face_contact && b.patch[t] == contact_patch) continue;
    a.triangles.push_back({id[b.triangles[t][0]], id[b.triangles[t][1]], id[b.triangles[t][2]]});
    a.patch.push_back(b.patch[t] + 6);
  }
  if (face_contact)
    for (std::size_t t = 0; t < na; ++t)
      if (a.patch[t] == contact_patch + 1) {
        a.triangles.push_back({a.triangles[t][0], a.triangles[t][2], a.triangles[t][1]});
        a.patch.push_back(contact_patch + 6);
      }
  return a;
}

// The volume of each region's tets.
std::vector<double> region_volumes(const geometry::TetMesh& m) {
  std::vector<double> v(*std::max_element(m.region.begin(), m.region.end()) + 1, 0.0);
  for (geometry::Index t = 0; t < m.nb_tets(); ++t) {
    const auto& k = m.tets[t];
    v[m.region[t]] += geometry::signed_volume(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]);
  }
  return v;
}
}  // namespace

TEST(Mesher, AssemblyWithAnInterfaceMeshesBothSolids) {
  const SurfaceMesh s = touching_boxes({1, 0, 0});
  const geometry::SurfaceCheck c = geometry::check_closed_surface(s);
  ASSERT_TRUE(c.ok()) << c.describe();
  EXPECT_EQ(c.interface_pairs, 32);  // the 4 x 4 squares of the shared face, two triangles each
  EXPECT_NEAR(c.enclosed_volume, 2.0, 1e-12);
  ASSERT_EQ(volume::check_boundary(s), "");
  const geometry::TetMesh mesh = volume::generate(s);
  const volume::ValidationReport r = volume::validate(mesh, s);
  EXPECT_TRUE(r.ok()) << r.describe();
  // One region per solid, each of volume 1, on its own side of the interface.
  const std::vector<double> v = region_volumes(mesh);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0], 1.0, 1e-12);
  EXPECT_NEAR(v[1], 1.0, 1e-12);
  for (geometry::Index t = 0; t < mesh.nb_tets(); ++t) {
    double x = 0;
    for (auto q : mesh.tets[t]) x += mesh.points[q].x / 4;
    EXPECT_EQ(mesh.region[t], x < 1.0 ? mesh.region[0] : 1 - mesh.region[0]);
  }
  // Both sides of the interface use its points: the solids are joined, node for node.
  std::vector<char> in_region[2] = {std::vector<char>(mesh.nb_points(), 0), std::vector<char>(mesh.nb_points(), 0)};
  for (geometry::Index t = 0; t < mesh.nb_tets(); ++t)
    for (auto q : mesh.tets[t]) in_region[mesh.region[t]][q] = 1;
  int shared = 0;
  for (geometry::Index q = 0; q < mesh.nb_points(); ++q) shared += in_region[0][q] && in_region[1][q];
  EXPECT_EQ(shared, 25);  // the 5 x 5 grid points of the shared face
}

TEST(Mesher, AssemblyTouchingAlongAnEdgeMeshesBothSolids) {
  const SurfaceMesh s = touching_boxes({1, 1, 0});
  const geometry::SurfaceCheck c = geometry::check_closed_surface(s);
  ASSERT_TRUE(c.ok()) << c.describe();
  EXPECT_EQ(c.interface_pairs, 0);
  const geometry::TetMesh mesh = volume::generate(s);
  EXPECT_TRUE(volume::validate(mesh, s).ok()) << volume::validate(mesh, s).describe();
  const std::vector<double> v = region_volumes(mesh);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0] + v[1], 2.0, 1e-12);
  EXPECT_NEAR(v[0], 1.0, 1e-12);
}

TEST(Mesher, SameInputSameMeshBitForBit) {
  const SurfaceMesh s = cube_void();
  const geometry::TetMesh a = volume::generate(s);
  const geometry::TetMesh b = volume::generate(s);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(geometry::Vec3)), 0);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.region, b.region);
}

// Scaling the input by a power of two scales every coordinate and every rounded result
// exactly, so the mesh must be the same, scaled. The scales reach the two ends of the
// validity test's single-precision accept: at 2^-40 its values fall below its floor (it
// accepts nothing and the double test decides all), at 2^45 the coordinates pass its
// range guard (it is off).
TEST(Mesher, ScaledByAPowerOfTwoTheSameMesh) {
  const SurfaceMesh s = cube_void();
  const geometry::TetMesh want = volume::generate(s);
  for (const int e : {-40, -12, 20, 45}) {
    SurfaceMesh scaled = s;
    for (geometry::Vec3& p : scaled.points) p = std::ldexp(1.0, e) * p;
    const geometry::TetMesh got = volume::generate(scaled);
    EXPECT_TRUE(volume::validate(got, scaled).ok()) << "scale 2^" << e;
    EXPECT_EQ(got.tets, want.tets) << "scale 2^" << e;
    ASSERT_EQ(got.points.size(), want.points.size()) << "scale 2^" << e;
    std::size_t moved = 0;
    for (std::size_t v = 0; v < got.points.size(); ++v)
      moved += !(got.points[v] == std::ldexp(1.0, e) * want.points[v]);
    EXPECT_EQ(moved, 0u) << "scale 2^" << e;
  }
}

TEST(Mesher, MaxSizeGivesMoreTets) {
  const SurfaceMesh s = samples::box_surface({1, 1, 1}, 4, 4, 4);
  volume::MesherParams p;
  const auto coarse = volume::generate(s, p);
  p.max_size = 0.12;
  const auto fine = volume::generate(s, p);
  EXPECT_TRUE(volume::validate(fine, s).ok());
  EXPECT_GT(fine.nb_tets(), 3 * coarse.nb_tets());
}

namespace {
std::string refusal(const SurfaceMesh& s) {
  try {
    volume::generate(s);
  } catch (const geometry::Error& e) {
    EXPECT_EQ(e.code(), geometry::ErrorCode::InvalidMesh);
    return e.what();
  }
  return "";
}
SurfaceMesh cube() { return samples::box_surface({1, 1, 1}, 3, 3, 3); }
}  // namespace

TEST(MesherBadInput, OpenSurface) {
  SurfaceMesh s = cube();
  s.triangles.erase(s.triangles.begin() + 4);
  s.patch.pop_back();
  EXPECT_NE(refusal(s).find("open edge ("), std::string::npos);
}

TEST(MesherBadInput, NonManifoldEdge) {
  SurfaceMesh s = cube();
  const auto f = s.triangles[0];
  s.points.push_back({0.5, 0.5, 0.5});
  s.triangles.push_back({f[1], f[0], s.nb_points() - 1});
  s.patch.push_back(0);
  EXPECT_NE(refusal(s).find("non-manifold edge ("), std::string::npos);
}

TEST(MesherBadInput, InconsistentOrientation) {
  SurfaceMesh s = cube();
  std::swap(s.triangles[9][0], s.triangles[9][1]);
  const std::string m = refusal(s);
  EXPECT_NE(m.find("inconsistent orientation ("), std::string::npos) << m;
  EXPECT_NE(m.find("triangle 9"), std::string::npos) << m;
}

TEST(MesherBadInput, InwardOrientation) {
  SurfaceMesh s = cube();
  samples::flip(s);
  EXPECT_NE(refusal(s).find("inward orientation"), std::string::npos);
}

TEST(MesherBadInput, SelfIntersection) {
  SurfaceMesh s = cube();
  const int first = static_cast<int>(s.triangles.size());
  SurfaceMesh t = cube();
  for (auto& p : t.points) p = p + geometry::Vec3{0.5, 0.25, 0.3};
  samples::append(s, t, 10);  // the second cube's patches are 10-15
  s.patch_names[10] = "pin";
  const std::string m = refusal(s);
  // The five crossing pairs of lowest ids, in order (each a triangle of the first cube and
  // one of the second), each with its patch and a point between the two, then the count of
  // the others.
  EXPECT_NE(m.find("self-intersection: triangle "), std::string::npos) << m;
  std::istringstream lines(m);
  std::string line;
  std::vector<std::pair<int, int>> pairs;
  while (std::getline(lines, line)) {
    int t = -1, u = -1;
    char first_patch[64] = {}, second_patch[64] = {};
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(),
                    "self-intersection: triangle %d (%63[^)]) crosses triangle %d (%63[^)]) near (%lf, %lf, %lf)", &t,
                    first_patch, &u, second_patch, &x, &y, &z) != 7)
      continue;
    pairs.push_back({t, u});
    EXPECT_EQ(std::string(first_patch), "patch_" + std::to_string(s.patch[t])) << line;
    EXPECT_EQ(std::string(second_patch), s.patch[u] == 10 ? "pin" : "patch_" + std::to_string(s.patch[u])) << line;
    // Between the two cubes' overlap: inside [0.5, 1] x [0.25, 1] x [0.3, 1], give or take
    // a triangle.
    EXPECT_GT(x, 0.5 - 0.34) << line;
    EXPECT_LT(x, 1.0 + 0.34) << line;
  }
  ASSERT_EQ(pairs.size(), 5u) << m;
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end())) << m;
  for (const auto& [t, u] : pairs) {
    EXPECT_LT(t, first) << m;
    EXPECT_GE(u, first) << m;
  }
  EXPECT_NE(m.find(" more crossing pairs"), std::string::npos) << m;
}

TEST(MesherBadInput, DegenerateAndDuplicateTriangles) {
  SurfaceMesh s = cube();
  s.triangles.push_back(s.triangles[5]);
  s.patch.push_back(0);
  EXPECT_NE(refusal(s).find("duplicate triangle: triangle 108 repeats triangle 5"), std::string::npos);
  s = cube();
  s.points[s.triangles[2][2]] = (s.points[s.triangles[2][0]] + s.points[s.triangles[2][1]]) / 2.0;
  EXPECT_NE(refusal(s).find("degenerate triangle: triangle 2"), std::string::npos);
}

TEST(MesherBadInput, UnusedPoint) {
  SurfaceMesh s = cube();
  s.points.push_back({0.5, 0.5, 0.5});
  EXPECT_NE(refusal(s).find("point " + std::to_string(s.nb_points() - 1) + " is used by no triangle"),
            std::string::npos);
}

TEST(SizeField, FollowsTheBoundaryAndTheUserLimits) {
  const SurfaceMesh s = samples::box_surface({1, 1, 1}, 8, 8, 8);  // edges 0.125 and 0.177
  volume::SizeField field(s);
  const double at_face = field.size({0.5, 0.5, 0.0});
  EXPECT_GT(at_face, 0.07);
  EXPECT_LT(at_face, 0.3);
  EXPECT_LE(field.size({0.5, 0.5, 0.5}), 2.0 * field.size({0.5, 0.5, 0.01}) + 1e-12);  // step b: no larger inside
  volume::SizeFieldParams p;
  p.max_size = 0.05;
  EXPECT_DOUBLE_EQ(volume::SizeField(s, p).size({0.5, 0.5, 0.5}), 0.05);
  p = {};
  p.size_function = [](const geometry::Vec3& x) { return x.x < 0.5 ? 0.01 : 1.0; };
  volume::SizeField user(s, p);
  EXPECT_DOUBLE_EQ(user.size({0.25, 0.5, 0.5}), 0.01);
  EXPECT_DOUBLE_EQ(user.size({0.75, 0.5, 0.5}), field.size({0.75, 0.5, 0.5}));
}

TEST(SizeField, GradedBoundaryRefinesTheOctreeLocally) {
  const SurfaceMesh uniform = samples::box_surface({1, 1, 1}, 10, 10, 10);
  const SurfaceMesh graded = samples::box_surface({1, 1, 1}, 10, 10, 10, 100.0);
  volume::SizeField u(uniform), g(graded);
  EXPECT_GT(g.max_level(), u.max_level() + 3);
  // At the centroid of the smallest triangle (at the graded edge) the size is far smaller.
  std::size_t smallest = 0;
  double area = HUGE_VAL;
  for (std::size_t t = 0; t < graded.triangles.size(); ++t) {
    const auto& f = graded.triangles[t];
    const auto& P = graded.points;
    const double a = geometry::norm(geometry::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]));
    if (a < area) area = a, smallest = t;
  }
  const auto& f = graded.triangles[smallest];
  const geometry::Vec3 c = (graded.points[f[0]] + graded.points[f[1]] + graded.points[f[2]]) / 3.0;
  EXPECT_LT(g.size(c), u.size(c) / 8);
}

// The benchmark surfaces of shared/tools/make_corpus.py (made with gmsh's OpenCASCADE
// kernel), at their small size: sphere, torus, cube with inclined void, L-bracket with a
// fillet and three holes, 20:1 plate, box graded 100:1 toward an edge.
TEST(Mesher, BenchmarkCorpusSmall) {
  const auto dir = test::small_corpus();
  if (!dir) GTEST_SKIP() << "make_corpus.py did not run (no ../shared, or gmsh's python module missing)";
  for (const char* name : {"sphere", "torus", "cube_void", "bracket", "plate", "graded"}) {
    const SurfaceMesh s = geometry::read_surface(*dir / (std::string(name) + "_s.off"));
    const geometry::TetMesh mesh = volume::generate(s);
    const auto r = volume::validate(mesh, s);
    EXPECT_TRUE(r.ok()) << name << ": " << r.describe();
    EXPECT_GT(mesh.nb_tets(), 5000) << name;
  }
}
