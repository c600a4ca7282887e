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
geometry::TetMesh cracked_mesh(const geometry::SurfaceMesh& body, const cracks::CrackSpec& spec, double far) {
  const geometry::CrackedSurface cs = cracks::insert(body, {spec}, {0.3, far});
  geometry::TetMesh mesh = volume::generate(cs);
  volume::ImproveParams ip;
  ip.point_side = cs.point_side;
  volume::improve(mesh, ip);
  for (std::size_t k = 0; k < cs.fronts.size(); ++k)
    mesh.lines.push_back({cs.crack_names[k] + "_front", cs.fronts[k].points, cs.fronts[k].closed});
  return mesh;
}

geometry::TetMesh penny_mesh() {
  const cracks::CrackSpec spec{"penny", cracks::PennyCrack{CENTRE, {0, 0, 1}, RADIUS}, FRONT_SIZE};
  return cracked_mesh(samples::box_surface({1, 1, 1}, 8, 8, 8), spec, 0.125);
}

// A semi-elliptical surface crack (depth 0.3, half length 0.4, front size 0.03) from the
// top face z = 1 of a 2 x 1 x 1 plate, in the plane x = 1.
constexpr double DEPTH = 0.3, HALF = 0.4, SURFACE_FRONT = 0.03;
geometry::TetMesh surface_crack_mesh() {
  const cracks::CrackSpec spec{
      "s", cracks::SemiEllipticalCrack{{1, 0.5, 1}, {1, 0, 0}, {0, 0, -1}, DEPTH, HALF}, SURFACE_FRONT};
  return cracked_mesh(samples::box_surface({2, 1, 1}, 20, 10, 10), spec, 0.1);
}

// Points a front size apart on the half ellipse of depth a and half length c in the crack
// plane x = 1, from parametric angle phi0 to pi - phi0 (0: on the top face).
std::vector<Vec3> half_ellipse(double a, double c, double phi0) {
  const int n = static_cast<int>(std::ceil(std::numbers::pi * 0.5 * (a + c) / SURFACE_FRONT));
  std::vector<Vec3> front;
  for (int i = 0; i <= n; ++i) {
    const double phi = phi0 + (std::numbers::pi - 2 * phi0) * i / n;
    front.push_back({1.0, 0.5 + c * std::cos(phi), 1.0 - a * std::sin(phi)});
  }
  return front;
}

std::string extension_error(const geometry::CrackedSurface& state, const cracks::FrontExtension& e) {
  try {
    cracks::extend_cracks(state, {e});
  } catch (const geometry::Error& error) {
    return error.what();
  }
  return "no error";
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

// The zone within three front sizes of an extension's band remeshed: valid, the kept tets
// kept, the volume as before, no refill tet below alpha 0.1.
volume::ZoneRemesh remeshed_around(const geometry::TetMesh& mesh, const geometry::CrackedSurface& state,
                                   const cracks::CrackExtension& extended, double front_size) {
  const auto zone = volume::zone_tets(mesh, state, extended.band, 3 * front_size);
  volume::ZoneRemesh r = volume::remesh_zone(mesh, zone, extended.boundary);
  const volume::ValidationReport report = volume::validate(r.mesh, r.cracks);
  EXPECT_TRUE(report.ok()) << report.describe();
  expect_kept(mesh, zone, r);
  EXPECT_NEAR(geometry::quality_stats(r.mesh).volume, geometry::quality_stats(mesh).volume, 1e-12);
  EXPECT_GT(r.stats.quality.alpha_min, 0.1);
  return r;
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

TEST(Zone, WidenedByALayerOfTetsStillRefills) {
  const geometry::TetMesh mesh = penny_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  const auto zone = volume::zone_tets(mesh, state, front_segments(mesh, state.fronts[0]), 2 * FRONT_SIZE);
  const auto wider = volume::widen_zone(mesh, state, zone);
  // A superset: every tet that shares a point with the zone is in it.
  std::vector<char> at_zone(mesh.points.size(), 0);
  for (std::size_t t = 0; t < zone.size(); ++t)
    if (zone[t])
      for (Index v : mesh.tets[t]) at_zone[v] = 1;
  std::size_t added = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    if (zone[t]) EXPECT_TRUE(wider[t]) << "tet " << t;
    const bool touches = std::any_of(mesh.tets[t].begin(), mesh.tets[t].end(), [&](Index v) { return at_zone[v]; });
    if (touches) EXPECT_TRUE(wider[t]) << "tet " << t;
    added += wider[t] && !zone[t];
  }
  EXPECT_GT(added, 0u);
  // Clean, so its cavity refills like any zone's.
  const volume::ZoneRemesh r = volume::remesh_zone(mesh, wider, state);
  EXPECT_TRUE(volume::validate(r.mesh, r.cracks).ok());
  expect_kept(mesh, wider, r);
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

  const volume::ZoneRemesh r = remeshed_around(mesh, state, extended, FRONT_SIZE);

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

TEST(CrackExtension, SurfaceCrackGrowsItsMouthAlongTheFace) {
  const geometry::TetMesh mesh = surface_crack_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  ASSERT_EQ(state.fronts.size(), 1u);
  ASSERT_FALSE(state.fronts[0].closed);
  // The new front: a larger half ellipse whose ends stop short of the top face (one end) and
  // overshoot it (the other): both are put onto the face.
  const double a = DEPTH + 2.2 * SURFACE_FRONT, c = HALF + 1.6 * SURFACE_FRONT;
  std::vector<Vec3> front = half_ellipse(a, c, 0.0);
  front.front().z -= 0.3 * SURFACE_FRONT;
  front.back() = front.back() + 0.3 * (front.back() - front[front.size() - 2]);
  const cracks::CrackExtension extended = cracks::extend_cracks(state, {{front, SURFACE_FRONT}});
  EXPECT_EQ(extended.layers[0], 2);
  EXPECT_EQ(volume::check_boundary(extended.boundary).find("twins"), std::string::npos);

  const volume::ZoneRemesh r = remeshed_around(mesh, state, extended, SURFACE_FRONT);

  // The new front's ends lie on the top face, near where the larger ellipse meets it.
  const geometry::CrackedSurface again = volume::crack_state(r.mesh);
  ASSERT_EQ(again.fronts.size(), 1u);
  EXPECT_FALSE(again.fronts[0].closed);
  const auto& P = r.mesh.points;
  const Vec3 &first = P[again.fronts[0].points.front()], &last = P[again.fronts[0].points.back()];
  EXPECT_EQ(first.z, 1.0);
  EXPECT_EQ(last.z, 1.0);
  EXPECT_NEAR(std::min(first.y, last.y), 0.5 - c, 0.3 * SURFACE_FRONT);
  EXPECT_NEAR(std::max(first.y, last.y), 0.5 + c, 0.3 * SURFACE_FRONT);

  // The mouth: the crack's edges on the top face run straight from one end to the other,
  // each with its points twinned, the face's triangles beside it on their own side.
  std::set<std::uint64_t> crack_edges;
  for (std::size_t t = 0; t < again.surface.triangles.size(); ++t)
    if (again.side[t] > 0)
      for (int i = 0; i < 3; ++i)
        crack_edges.insert(geometry::edge_key(again.surface.triangles[t][i], again.surface.triangles[t][(i + 1) % 3]));
  double mouth = 0.0, top_area = 0.0;
  for (std::size_t t = 0; t < again.surface.triangles.size(); ++t) {
    if (again.crack[t] != NO_INDEX) continue;
    const auto& tri = again.surface.triangles[t];
    const Vec3 centre = (P[tri[0]] + P[tri[1]] + P[tri[2]]) / 3.0;
    if (centre.z != 1.0) continue;
    top_area += 0.5 * geometry::norm(geometry::cross(P[tri[1]] - P[tri[0]], P[tri[2]] - P[tri[0]]));
    for (int i = 0; i < 3; ++i) {
      const Index u = tri[i], w = tri[(i + 1) % 3];
      EXPECT_EQ(P[u].z, 1.0);
      if (again.point_side[u] != 0) EXPECT_EQ(again.point_side[u], centre.x > 1.0 ? 1 : -1) << "point " << u;
      const Index ku = again.point_side[u] < 0 ? again.twin[u] : u, kw = again.point_side[w] < 0 ? again.twin[w] : w;
      if (centre.x > 1.0 && crack_edges.count(geometry::edge_key(ku, kw))) {
        EXPECT_EQ(P[u].x, 1.0);
        mouth += geometry::distance(P[u], P[w]);
      }
    }
  }
  EXPECT_NEAR(mouth, geometry::distance(first, last), 1e-12);
  EXPECT_NEAR(top_area, 2.0, 1e-12);
}

TEST(CrackExtension, SurfaceCrackRefusesAnEndFarFromTheSurfaceAndAMouthLeavingItsFace) {
  const geometry::TetMesh mesh = surface_crack_mesh();
  const geometry::CrackedSurface state = volume::crack_state(mesh);
  // A front whose ends turn away from the face (the arc from 40 to 140 degrees of a larger
  // ellipse): the lines through its end segments meet the face far beyond them.
  EXPECT_NE(extension_error(state, {half_ellipse(DEPTH + 0.06, HALF + 0.06, 0.7), SURFACE_FRONT})
                .find("does not reach the body's surface within three front sizes along its last segment"),
            std::string::npos);
  // A front whose last segment runs out through the side face y = 1 just below the top
  // face's edge: its end lands on the side face, and the mouth would have to turn the edge.
  std::vector<Vec3> past_edge = half_ellipse(DEPTH + 0.06, 0.47, 0.0);
  past_edge.front() = {1.0, 1.01, 0.995};
  const std::string across = extension_error(state, {past_edge, SURFACE_FRONT});
  EXPECT_NE(across.find("a mouth growing across a face border is not supported"), std::string::npos) << across;
}
