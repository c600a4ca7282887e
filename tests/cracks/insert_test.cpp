// Crack surfaces, their insertion with twins, and volume meshes that open along them.
#include "crackmesh/cracks/insert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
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
  for (const auto& [e, n] : edges)
    if (front.count(e.first) && front.count(e.second)) EXPECT_EQ(n, 1) << "chord " << e.first << "-" << e.second;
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
  volume::improve(mesh);
  expect_opens(mesh, cs);
  const auto q = geometry::quality_stats(mesh);
  EXPECT_NEAR(q.volume, 1.0, 1e-12);
  EXPECT_GT(q.alpha_min, 0.1);
}
