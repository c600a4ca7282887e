// Mesh improvement: the driver and the records (see improver.h).
#include "improver.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/geometry/stop.h"

namespace crackmesh::volume {
namespace detail {

namespace {
std::array<Index, 3> sorted3(Index a, Index b, Index c) {
  std::array<Index, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}
}  // namespace

Improver::Improver(geometry::TetMesh& mesh, const ImproveParams& params, ImproveStats& stats)
    : mesh_(mesh), params_(params), stats_(stats), nb_original_points_(mesh.nb_points()) {
  alive_.assign(mesh.tets.size(), 1);
  tet_quality_.resize(mesh.tets.size());
  for (Index t = 0; t < mesh.nb_tets(); ++t) tet_quality_[t] = static_cast<float>(quality(mesh.tets[t]));
  point_tets_.resize(mesh.points.size());
  for (Index t = 0; t < mesh.nb_tets(); ++t)
    for (Index v : mesh.tets[t]) point_tets_[v].push_back(t);
  fixed_.assign(mesh.points.size(), 0);
  settled_.assign(mesh.points.size(), 0);
  for (const Triangle& f : mesh.boundary) {
    for (Index v : f) {
      fixed_[v] = 1;
      last_fixed_ = std::max(last_fixed_, v);
    }
    boundary_faces_.insert(sorted3(f[0], f[1], f[2]));
  }
}

double Improver::quality(const Tet& t) const {
  const auto& P = mesh_.points;
  return geometry::radius_ratio(P[t[0]], P[t[1]], P[t[2]], P[t[3]]);
}

bool Improver::is_bad(Index t) const {
  const auto& P = mesh_.points;
  const Tet& k = mesh_.tets[t];
  if (tet_quality_[t] < params_.alpha_target) return true;
  const double g = geometry::gamma_measure(P[k[0]], P[k[1]], P[k[2]], P[k[3]]);
  return g < params_.gamma_low || g > params_.gamma_high;
}

bool Improver::positive(const Tet& t) const {
  const auto& P = mesh_.points;
  if (!params_.point_side.empty()) {
    int sides = 0;
    for (Index v : t)
      if (v < static_cast<Index>(params_.point_side.size()))
        sides |= params_.point_side[v] > 0 ? 1 : (params_.point_side[v] < 0 ? 2 : 0);
    if (sides == 3) return false;  // it would join the two sides of a crack
  }
  return geometry::orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) > 0;
}

Index Improver::add_tet(const Tet& t, Index region) {
  const Index id = mesh_.nb_tets();
  mesh_.tets.push_back(t);
  mesh_.region.push_back(region);
  alive_.push_back(1);
  tet_quality_.push_back(static_cast<float>(quality(t)));
  for (Index v : t) point_tets_[v].push_back(id);
  unsettle(t);
  return id;
}

Index Improver::add_point(const Vec3& p) {
  const Index v = mesh_.nb_points();
  mesh_.points.push_back(p);
  point_tets_.emplace_back();
  fixed_.push_back(0);
  settled_.push_back(0);
  ++stats_.inserted_points;
  return v;
}

void Improver::drop_last_point() {
  mesh_.points.pop_back();
  point_tets_.pop_back();
  fixed_.pop_back();
  settled_.pop_back();
  --stats_.inserted_points;
}

void Improver::kill_tet(Index t) {
  alive_[t] = 0;
  unsettle(mesh_.tets[t]);
  for (Index v : mesh_.tets[t]) {
    auto& list = point_tets_[v];
    list.erase(std::find(list.begin(), list.end(), t));
  }
}

std::vector<Index> Improver::tets_with(Index a, Index b) const {
  std::vector<Index> out;
  for (Index t : point_tets_[a]) {
    const Tet& k = mesh_.tets[t];
    if (k[0] == b || k[1] == b || k[2] == b || k[3] == b) out.push_back(t);
  }
  return out;
}

bool Improver::is_boundary_face(Index a, Index b, Index c) const {
  if (!fixed_[a] || !fixed_[b] || !fixed_[c]) return false;  // boundary faces have fixed points only
  return boundary_faces_.count(sorted3(a, b, c)) > 0;
}

void Improver::run() {
  for (int round = 0; round < params_.rounds; ++round) {
    // Smoothing with validity checks (paper 2.3.1).
    for (int pass = 0; pass < params_.smoothing_passes; ++pass) {
      geometry::check_stop();
      std::int64_t moved = 0;
      for (Index v = 0; v < mesh_.nb_points(); ++v)
        if (!fixed_[v] && !settled_[v] && !point_tets_[v].empty() && smooth_laplacian(v)) ++moved;
      stats_.smoothing_moves += moved;
      if (moved == 0) break;
    }
    // Quality evaluation and local improvement of the bad tets, worst first (2.3.2).
    std::vector<std::pair<double, Index>> bad;
    for (Index t = 0; t < mesh_.nb_tets(); ++t)
      if (alive_[t] && is_bad(t)) bad.push_back({tet_quality_[t], t});
    std::sort(bad.begin(), bad.end());
    if (bad.empty()) break;
    for (const auto& [q, t] : bad) {
      if (!alive_[t] || !is_bad(t)) continue;
      const Tet k = mesh_.tets[t];
      bool done = false;
      for (const auto& e : geometry::TET_EDGES)
        if (params_.edge_removal && !done && alive_[t]) done = remove_edge(k[e[0]], k[e[1]]);
      for (int f = 0; f < 4 && params_.face_removal && !done && alive_[t]; ++f) done = flip_face(t, f);
      for (int f = 0; f < 4 && params_.face_removal && !done && alive_[t]; ++f) done = remove_faces(t, f);
      for (int i = 0; i < 4 && !done && alive_[t]; ++i)
        if (!fixed_[k[i]]) done = smooth_optimise(k[i]) && !is_bad(t);
      for (int i = 0; i < 4 && params_.point_removal && !done && alive_[t]; ++i) done = remove_point(k[i]);
      if (!done && alive_[t]) refill_cavity(t);
    }
  }
  // Compact: drop dead tets and inserted points nothing uses any more.
  std::vector<Index> used(mesh_.points.size(), 0);
  std::vector<Tet> tets;
  std::vector<Index> region;
  for (Index t = 0; t < mesh_.nb_tets(); ++t)
    if (alive_[t]) {
      tets.push_back(mesh_.tets[t]);
      region.push_back(mesh_.region[t]);
      for (Index v : mesh_.tets[t]) used[v] = 1;
    }
  for (const Triangle& f : mesh_.boundary)
    for (Index v : f) used[v] = 1;
  std::vector<Index> new_id(mesh_.points.size(), geometry::NO_INDEX);
  std::vector<Vec3> points;
  for (Index v = 0; v < mesh_.nb_points(); ++v)
    if (used[v] || (v < nb_original_points_ && v <= last_fixed_)) {  // (removed points go)
      new_id[v] = static_cast<Index>(points.size());
      points.push_back(mesh_.points[v]);
    }
  for (Tet& k : tets)
    for (Index& v : k) v = new_id[v];
  for (Triangle& f : mesh_.boundary)
    for (Index& v : f) v = new_id[v];
  mesh_.points = std::move(points);
  mesh_.tets = std::move(tets);
  mesh_.region = std::move(region);
}

}  // namespace detail

void improve(geometry::TetMesh& mesh, const ImproveParams& params, ImproveStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  ImproveStats local;
  ImproveStats& s = stats ? *stats : local;
  s = ImproveStats{};
  detail::Improver(mesh, params, s).run();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace crackmesh::volume
