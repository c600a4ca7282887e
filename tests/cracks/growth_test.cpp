// Crack growth's mesh part: a zone around the front cut out and refilled, conforming to
// the kept tets, and cracks extended by a band to a new front.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "crackmesh/cracks/extend.h"
#include "crackmesh/cracks/insert.h"
#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"
#include "crackmesh/volume/validate.h"
#include "crackmesh/volume/zone.h"
#include "surfaces.h"

using namespace crackmesh;
using geometry::Index;
using geometry::NO_INDEX;
using geometry::Vec3;

namespace {

constexpr double RADIUS = 0.15, FRONT_SIZE = 0.02;
const Vec3 CENTRE{0.5, 0.5, 0.5};

// A penny crack of radius 0.15 (front size 0.02) in the unit cube, meshed and improved,
// its front a line as the pipeline writes it.
geometry::TetMesh penny_mesh() {
  const geometry::SurfaceMesh cube = samples::box_surface({1, 1, 1}, 8, 8, 8);
  const cracks::CrackSpec spec{"penny", cracks::PennyCrack{CENTRE, {0, 0, 1}, RADIUS}, FRONT_SIZE};
  const geometry::CrackedSurface cs = cracks::insert(cube, {spec}, {0.3, 0.125});
  geometry::TetMesh mesh = volume::generate(cs);
  volume::ImproveParams ip;
  ip.point_side = cs.point_side;
  volume::improve(mesh, ip);
  for (std::size_t k = 0; k < cs.fronts.size(); ++k)
    mesh.lines.push_back({cs.crack_names[k] + "_front", cs.fronts[k].points, cs.fronts[k].closed});
  return mesh;
}

std::vector<std::array<Vec3, 3>> front_segments(const geometry::TetMesh& mesh, const geometry::CrackFront& f) {
  std::vector<std::array<Vec3, 3>> segments;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const Vec3 &a = mesh.points[f.points[i]], &b = mesh.points[f.points[(i + 1) % f.points.size()]];
    segments.push_back({a, b, b});
  }
  return segments;
}

// The kept tets of `before` (not in `zone`) are tets of `after` through `previous`, in
// order, and every point of them kept its coordinates bit for bit.
void expect_kept(const geometry::TetMesh& before, const std::vector<char>& zone, const volume::ZoneRemesh& after) {
  std::size_t k = 0;
  for (std::size_t t = 0; t < before.tets.size(); ++t) {
    if (zone[t]) continue;
    ASSERT_LT(k, after.mesh.tets.size());
    const geometry::Tet& now = after.mesh.tets[k++];
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(after.previous[now[i]], before.tets[t][i]) << "kept tet " << t;
      ASSERT_EQ(after.mesh.points[now[i]], before.points[before.tets[t][i]]);
    }
  }
}

// Radius of a point about the crack's axis, in the crack plane.
double radius_of(const Vec3& p) { return std::hypot(p.x - CENTRE.x, p.y - CENTRE.y); }

}  // namespace

TEST(CrackState, FindsTheTwinsAndFrontOfAMesh) {
  const geometry::TetMesh mesh = penny_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  ASSERT_EQ(state.crack_names, std::vector<std::string>{"penny"});
  std::size_t twins = 0;
  for (std::size_t v = 0; v < state.twin.size(); ++v)
    if (state.twin[v] != NO_INDEX) {
      ++twins;
      EXPECT_EQ(state.twin[state.twin[v]], static_cast<Index>(v));
      EXPECT_EQ(state.point_side[v], -state.point_side[state.twin[v]]);
    }
  EXPECT_GT(twins, 100u);
  EXPECT_EQ(state.fronts[0].points, mesh.lines[0].points);
}

TEST(Zone, AroundTheFrontIsACleanCavityAndRefillsConforming) {
  const geometry::TetMesh mesh = penny_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  const std::vector<char> zone = volume::zone_tets(mesh, state, front_segments(mesh, state.fronts[0]), 3 * FRONT_SIZE);
  const auto in_zone = std::count(zone.begin(), zone.end(), 1);
  // Every tet at a front point is in; the zone is a small share of the mesh.
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (Index v : mesh.tets[t])
      if (std::find(state.fronts[0].points.begin(), state.fronts[0].points.end(), v) != state.fronts[0].points.end()) {
        EXPECT_TRUE(zone[t]);
      }
  EXPECT_GT(in_zone, 500);
  EXPECT_LT(in_zone, static_cast<long>(mesh.tets.size() / 2));

  const volume::ZoneRemesh r = volume::remesh_zone(mesh, zone, state);
  EXPECT_TRUE(volume::validate(r.mesh, r.cracks).ok());
  expect_kept(mesh, zone, r);
  EXPECT_EQ(r.stats.kept_tets + r.stats.new_tets, r.mesh.nb_tets());
  EXPECT_NEAR(geometry::quality_stats(r.mesh).volume, 1.0, 1e-12);
  EXPECT_GT(r.stats.quality.alpha_min, 0.1);
  EXPECT_GT(r.stats.quality.alpha_mean, 0.75);
  // The crack still opens all round: the state found again on the new mesh has as many twins.
  const geometry::CrackedSurface again = volume::crack_state(r.mesh);
  EXPECT_EQ(std::count_if(again.twin.begin(), again.twin.end(), [](Index w) { return w != NO_INDEX; }),
            std::count_if(state.twin.begin(), state.twin.end(), [](Index w) { return w != NO_INDEX; }));
}

TEST(Zone, RemeshingTwiceGivesTheSameMesh) {
  const geometry::TetMesh mesh = penny_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  const auto zone = volume::zone_tets(mesh, state, front_segments(mesh, state.fronts[0]), 2 * FRONT_SIZE);
  const volume::ZoneRemesh a = volume::remesh_zone(mesh, zone, state), b = volume::remesh_zone(mesh, zone, state);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
}

TEST(Zone, RefusesANewBoundaryThatDropsAKeptFace) {
  const geometry::TetMesh mesh = penny_mesh();
  geometry::CrackedSurface state = volume::crack_state(mesh);
  const auto zone = volume::zone_tets(mesh, state, front_segments(mesh, state.fronts[0]), 2 * FRONT_SIZE);
  geometry::CrackedSurface bad = state;
  bad.surface.triangles[0] = {bad.surface.triangles[0][0], bad.surface.triangles[0][2], bad.surface.triangles[0][1]};
  bad.surface.triangles[0] = bad.surface.triangles[1];
  try {
    volume::remesh_zone(mesh, zone, bad);
    FAIL() << "a boundary without a kept tet's face was taken";
  } catch (const geometry::Error& e) {
    EXPECT_EQ(e.code(), geometry::ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("drops the face"), std::string::npos) << e.what();
  }
}

TEST(CrackExtension, PennyGrowsByABandAndTheZoneRefillsAroundIt) {
  const geometry::TetMesh mesh = penny_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  // The new front: a circle 2.4 front sizes further out, points a front size apart.
  const double grown = RADIUS + 2.4 * FRONT_SIZE;
  const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * grown / FRONT_SIZE));
  cracks::FrontExtension ext;
  ext.front_size = FRONT_SIZE;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * i / n;
    ext.front.push_back(CENTRE + Vec3{grown * std::cos(phi), grown * std::sin(phi), 0});
  }
  const cracks::CrackExtension extended = cracks::extend_cracks(state, {ext});
  EXPECT_EQ(extended.layers[0], 2);  // 2.4 front sizes: two rows
  EXPECT_EQ(volume::check_boundary(extended.boundary).find("twins"), std::string::npos);

  std::vector<std::array<Vec3, 3>> near = extended.band;
  const auto zone = volume::zone_tets(mesh, state, near, 3 * FRONT_SIZE);
  const volume::ZoneRemesh r = volume::remesh_zone(mesh, zone, extended.boundary);
  const volume::ValidationReport report = volume::validate(r.mesh, r.cracks);
  EXPECT_TRUE(report.ok()) << report.describe();
  expect_kept(mesh, zone, r);
  EXPECT_NEAR(geometry::quality_stats(r.mesh).volume, 1.0, 1e-12);
  EXPECT_GT(r.stats.quality.alpha_min, 0.1);

  // The new front is the circle asked for, a line of the mesh; every crack point off it
  // has a twin, and the old front's points are inside the crack now.
  const geometry::CrackedSurface again = volume::crack_state(r.mesh);
  ASSERT_EQ(again.fronts.size(), 1u);
  EXPECT_EQ(again.fronts[0].points.size(), static_cast<std::size_t>(n));
  for (Index v : again.fronts[0].points) EXPECT_NEAR(radius_of(r.mesh.points[v]), grown, 1e-12);
  for (Index v : state.fronts[0].points) {
    const Index now = r.renumbered[v];
    ASSERT_NE(now, NO_INDEX);
    EXPECT_NE(again.twin[now], NO_INDEX) << "old front point " << v;
  }
  // The crack's area per side grew by the band's.
  double upper = 0.0;
  for (std::size_t t = 0; t < again.surface.triangles.size(); ++t)
    if (again.side[t] > 0) {
      const auto& tri = again.surface.triangles[t];
      upper += 0.5 * geometry::norm(geometry::cross(again.surface.points[tri[1]] - again.surface.points[tri[0]],
                                                    again.surface.points[tri[2]] - again.surface.points[tri[0]]));
    }
  const double polygon = 0.5 * n * grown * grown * std::sin(2 * std::numbers::pi / n);
  EXPECT_NEAR(upper, polygon, 1e-3 * polygon);
}
