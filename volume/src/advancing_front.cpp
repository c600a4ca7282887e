// The advancing front (paper 2.2): the driver, the geometry-based phase and the
// topology-based phase. Back-tracking is in backtracking.cpp.
//
// Phases are kept per face: every face starts in the geometry phase, and the heap serves
// geometry faces first, smallest area first (paper 2.2.1). A face that fails there moves
// to the topology phase at once, behind every geometry face: by its turn the front around
// it has moved on, and most such faces have been closed by their neighbours' tets. (The
// paper retries a rejected face once in the geometry phase; measured, that retry is
// futile: 6 of 66,565 retries made a tet on sphere_l, and they were 14% of the attempts.)
// A face that fails in the topology phase waits, and is retried once a tet is made near
// it. When every live face waits, the front is stuck and the smallest stuck face is
// back-tracked (paper 2.2.3).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/stop.h"
#include "crackmesh/volume/mesher.h"
#include "front_mesher.h"
#include "input_check.h"

namespace crackmesh::volume {
namespace detail {
namespace {

constexpr double IDEAL_HEIGHT = 1.0;  // paper 2.2.1: the ideal point lies one octree size above the centroid
// The topology phase's nearby points: those within TOPOLOGY_REACH x h of the base's
// centroid on every axis (h: the size there, or the base's longest edge if longer). Of the
// apexes the phase took on cube_void_l with a reach of 2, 98% lay within 1 h and 99.8%
// within 1.25 h, none beyond 1.75 h; the faces a reach gathers grow as its cube, and the
// phase's time with them (1.25 against 2: a quarter of the faces, the front 3.5% faster on
// cube_void_l and bracket_l, the same quality after improvement on the corpus).
constexpr double TOPOLOGY_REACH = 1.25;

Aabb box_around(const Vec3& c, double r) { return {c - Vec3{r, r, r}, c + Vec3{r, r, r}}; }

}  // namespace

// Tries candidates (quality, point id) in the given order; NO_INDEX in the list stands
// for nothing. Returns true when a tet was made.
bool FrontMesher::try_candidates(Index f, std::span<const std::pair<double, Index>> ranked, std::size_t max_tries) {
  std::size_t tries = 0;
  for (const auto& [q, p] : ranked) {
    if (tries++ >= max_tries) break;
    if (try_point(f, p)) return true;
  }
  return false;
}

// Most failing candidates lie behind a front face across one of the base's edges (two
// thirds of the failing validity tests on the corpus): the edge guards refuse those with
// an orient3d per edge, which is_valid_tet would refuse too (see find_edge_guards), at a
// tenth of its cost. They are found once per base, before its first candidate. (Found
// only after a first failure, since most bases take their first candidate, they left the
// first candidates behind a guard to full tests: 213k of 1.26M on cube_void_l, and the
// front took 1.5-2.5% longer.)
bool FrontMesher::try_point(Index f, Index p) {
  if (guards_for_ != f) find_edge_guards(f);
  if (behind_guard(p)) return false;
  if (!is_valid_tet(f, p)) return false;
  make_tet(f, p);
  wake_gathered();
  return true;
}

bool FrontMesher::try_geometry(Index f) {
  const FrontFace face = faces_[f];
  const Vec3 a = points_[face.v[0]], b = points_[face.v[1]], c = points_[face.v[2]];
  const Vec3 normal = geometry::normalized(cross(b - a, c - a));
  const Vec3 centroid = (a + b + c) / 3.0;
  const double edge = (distance(a, b) + distance(b, c) + distance(c, a)) / 3.0;
  const double h = std::clamp(size_.size(centroid), params_.shrink * edge, params_.growth * edge);
  const double height = IDEAL_HEIGHT * h;
  const Vec3 ideal = centroid + height * normal;
  const double radius = params_.search_radius * height;
  const double keep_away = params_.min_new_distance * height;

  // The neighbourhood every candidate tet lies in: the base face and the search sphere.
  const double reach = std::max(radius, keep_away);
  Aabb region = box_around(ideal, reach);
  for (const Vec3& v : {a, b, c}) region.extend(v);
  gather(region);

  // Candidate region: a sphere around the ideal point, above the lower bound height.
  // (The points in it are picked out first, without a branch per point.)
  ranked_.resize(near_points_.size());
  std::size_t nb_in = 0;
  bool crowded = false;  // an existing point is too close to the ideal one to add it
  const double lowest = params_.min_height * height;
  for (const Index q : near_points_) {
    const Vec3& pq = points_[q];
    const double d2 = squared_distance(pq, ideal);
    crowded |= d2 < keep_away * keep_away;
    ranked_[nb_in].second = q;
    nb_in += (q != face.v[0]) & (q != face.v[1]) & (q != face.v[2]) & (d2 <= radius * radius) &
             (dot(pq - centroid, normal) >= lowest);
  }
  ranked_.resize(nb_in);
  const geometry::RadiusRatioOnBase ratio_on_base(a, b, c);
  for (auto& [quality, q] : ranked_) quality = ratio_on_base(points_[q]);
  std::sort(ranked_.begin(), ranked_.end(),
            [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });

  const double ideal_quality = ratio_on_base(ideal);
  // Existing points first when they are nearly as good as a new one.
  std::size_t good = 0;
  while (good < ranked_.size() && ranked_[good].first >= 0.8 * ideal_quality) ++good;
  const std::span<const std::pair<double, Index>> all(ranked_);
  if (try_candidates(f, all.first(good), 8)) {
    ++stats_.geometry_tets;
    return true;
  }
  // The ideal point may be inserted when nothing crowds it and no front face is near.
  bool may_insert = !crowded;
  if (may_insert) {
    const double clear2 = 0.25 * height * height;
    const BoxF clear_box = BoxF::outward(box_around(ideal, 0.5 * height));
    // (The near faces whose boxes meet clear_box, four boxes a test.)
    for (std::size_t block = 0; block < near_blocks() && may_insert; ++block)
      for (unsigned m = near_boxes_[block].overlapping(clear_box); m != 0; m &= m - 1) {
        const NearFace& o = near_faces_[4 * block + static_cast<std::size_t>(__builtin_ctz(m))];
        if (o.id != f &&
            geometry::squared_distance_to_triangle(ideal, points_[o.v[0]], points_[o.v[1]], points_[o.v[2]]) < clear2) {
          may_insert = false;
          break;
        }
      }
  }
  if (may_insert) {
    const Index p = add_point(ideal);
    if (try_point(f, p)) {
      ++stats_.geometry_tets;
      return true;
    }
    // Not taken: forget the point (it is the last one and nothing refers to it).
    points_.pop_back();
    --stats_.inserted_points;
  }
  if (try_candidates(f, all.subspan(good), 8)) {
    ++stats_.geometry_tets;
    return true;
  }
  return false;
}

bool FrontMesher::try_topology(Index f) {
  const FrontFace face = faces_[f];
  const Vec3 a = points_[face.v[0]], b = points_[face.v[1]], c = points_[face.v[2]];
  const Vec3 centroid = (a + b + c) / 3.0;
  const double longest = std::max({distance(a, b), distance(b, c), distance(c, a)});
  const double h = std::max(size_.size(centroid), longest);
  ranked_.clear();
  Aabb region = box_around(centroid, TOPOLOGY_REACH * h);
  for (const Vec3& v : {a, b, c}) region.extend(v);
  gather(region);
  // Most nearby points lie behind a face across a base edge (the valid one came 14th in
  // the ranking, on average, without this filter).
  find_edge_guards(f);
  const geometry::RadiusRatioOnBase ratio_on_base(a, b, c);
  for (const Index q : near_points_) {
    if (q == face.v[0] || q == face.v[1] || q == face.v[2]) continue;
    const Vec3& pq = points_[q];
    if (geometry::orient3d(a, b, c, pq) <= 0 || behind_guard(q)) continue;
    const double ratio = ratio_on_base(pq);
    // Four boundary points in one plane (a planar crack or face) make a tet that is positive
    // only by rounding, and that no later stage can mend: its points cannot move.
    if (ratio < 1e-6 && q < nb_input_points_ && face.v[0] < nb_input_points_ && face.v[1] < nb_input_points_ &&
        face.v[2] < nb_input_points_)
      continue;
    ranked_.push_back({ratio, q});
  }
  std::sort(ranked_.begin(), ranked_.end(),
            [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  if (try_candidates(f, ranked_, 40)) {
    ++stats_.topology_tets;
    return true;
  }
  return false;
}

void FrontMesher::run() {
  std::int64_t last_report = 0;
  std::vector<Index> waiting;
  for (;;) {
    while (!heap_.empty()) {
      geometry::check_stop();
      const HeapEntry e = heap_.top();
      heap_.pop();
      const FrontFace& face = faces_[e.face()];
      if (!face.alive || face.stamp != e.stamp() || face.waiting) continue;
      // (No reference into faces_ survives the attempt: making a tet may grow it.)
      const bool geometry_phase = face.phase == GEOMETRY;
      const bool made = geometry_phase ? try_geometry(e.face()) : try_topology(e.face());
      ++(geometry_phase ? stats_.geometry_attempts : stats_.topology_attempts);
      if (made) {
        if (params_.max_tets > 0 && stats_.tets > params_.max_tets)
          throw geometry::Error(geometry::ErrorCode::InvalidArgument,
                                "the mesh passed the limit of " + std::to_string(params_.max_tets) +
                                    " tets (--max-tets); raise the limit or the element size");
        if (params_.progress && stats_.tets - last_report >= 20000) {
          last_report = stats_.tets;
          params_.progress(stats_.tets, nb_alive_faces_);
        }
        continue;
      }
      FrontFace& failed = faces_[e.face()];
      if (failed.phase == GEOMETRY) {
        failed.phase = TOPOLOGY;
        failed.stamp += 1;
        push(e.face());
        continue;
      }
      failed.waiting = true;
      ++nb_waiting_;
      waiting.push_back(e.face());
    }
    if (nb_alive_faces_ == 0) break;
    // The heap is empty: every live face failed in the topology phase and waits, and
    // nothing changed near it since. The smallest is back-tracked (which wakes the faces
    // around it).
    std::vector<Index> alive;
    for (Index f : waiting)
      if (faces_[f].alive && faces_[f].waiting) alive.push_back(f);
    std::sort(alive.begin(), alive.end());
    alive.erase(std::unique(alive.begin(), alive.end()), alive.end());
    waiting = alive;
    if (alive.empty()) fail(NO_INDEX, "the front has faces left but none is waiting");
    Index smallest = alive.front();
    for (Index f : alive)
      if (faces_[f].area < faces_[smallest].area) smallest = f;
    backtrack(smallest);
  }
}

}  // namespace detail

namespace {

geometry::TetMesh generate_impl(const geometry::SurfaceMesh& boundary, const geometry::CrackedSurface* cracks,
                                const MesherParams& params, MesherStats* stats) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  detail::AabbTree boundary_tree;
  const std::string problems =
      cracks ? detail::check_boundary(*cracks, boundary_tree) : detail::check_boundary(boundary, boundary_tree);
  if (!problems.empty())
    throw geometry::Error(geometry::ErrorCode::InvalidMesh, "the boundary cannot be meshed:\n" + problems);
  MesherStats local;
  MesherStats& s = stats ? *stats : local;
  s = MesherStats{};
  SizeFieldParams sp;
  sp.max_size = params.max_size;
  sp.min_size = params.min_size;
  sp.grading = params.grading;
  sp.size_function = params.size_function;
  const SizeField size(boundary, sp);
  s.octree_cells = static_cast<std::int64_t>(size.nb_cells());
  const auto t1 = Clock::now();
  detail::FrontMesher mesher(boundary, cracks, size, params, s, std::move(boundary_tree));
  mesher.run();
  geometry::TetMesh mesh = mesher.result(boundary);
  const auto t2 = Clock::now();
  s.tets = mesh.nb_tets();
  s.seconds_octree = std::chrono::duration<double>(t1 - t0).count();
  s.seconds_front = std::chrono::duration<double>(t2 - t1).count();
  s.seconds_total = std::chrono::duration<double>(t2 - t0).count();
  return mesh;
}

}  // namespace

geometry::TetMesh generate(const geometry::SurfaceMesh& boundary, const MesherParams& params, MesherStats* stats) {
  return generate_impl(boundary, nullptr, params, stats);
}

geometry::TetMesh generate(const geometry::CrackedSurface& boundary, const MesherParams& params, MesherStats* stats) {
  return generate_impl(boundary.surface, &boundary, params, stats);
}

}  // namespace crackmesh::volume
