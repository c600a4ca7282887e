// Smoothing of interior points: Laplacian with validity checks (paper 2.3.1, eq. 2) and
// optimisation of a point's worst incident tet.
#include <algorithm>
#include <cmath>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "improver.h"

namespace crackmesh::volume::detail {

// The worst radius ratio of v's tets with v moved to `at`; valid is false when one of
// them would not be positively oriented (exact test). Stops early, returning a value
// below `stop_below`, as soon as one tet is that bad (the caller then rejects the move);
// a complete evaluation leaves each tet's quality in ball_quality_, in point_tets_ order.
double Improver::ball_min_quality(Index v, const Vec3& at, bool& valid, double stop_below) const {
  const auto& P = mesh_.points;
  double worst = HUGE_VAL;
  valid = true;
  ball_quality_.clear();
  ball_vertex_ = v;
  ball_at_ = at;
  for (Index t : point_tets_[v]) {
    Vec3 q[4];
    for (int i = 0; i < 4; ++i) q[i] = mesh_.tets[t][i] == v ? at : P[mesh_.tets[t][i]];
    if (geometry::orient3d(q[0], q[1], q[2], q[3]) <= 0) {
      valid = false;
      return 0.0;
    }
    const double alpha = geometry::radius_ratio(q[0], q[1], q[2], q[3]);
    ball_quality_.push_back(static_cast<float>(alpha));
    worst = std::min(worst, alpha);
    if (worst < stop_below) {
      ball_quality_.clear();
      return worst;
    }
  }
  return worst;
}

double Improver::ball_min_cached(Index v) const {
  double worst = HUGE_VAL;
  for (Index t : point_tets_[v]) worst = std::min(worst, static_cast<double>(tet_quality_[t]));
  return worst;
}

// Moves v to `to`, just evaluated completely by ball_min_quality (its qualities are reused).
void Improver::move_point(Index v, const Vec3& to) {
  mesh_.points[v] = to;
  const auto& tets = point_tets_[v];
  const bool cached = ball_vertex_ == v && ball_at_ == to && ball_quality_.size() == tets.size();
  for (std::size_t k = 0; k < tets.size(); ++k) {
    tet_quality_[tets[k]] = cached ? ball_quality_[k] : static_cast<float>(quality(mesh_.tets[tets[k]]));
    unsettle(mesh_.tets[tets[k]]);
  }
}

bool Improver::smooth_laplacian(Index v) {
  // Eq. 2 with unit weights over the points connected to v; balls already good enough
  // are left alone.
  settled_[v] = 1;  // until a move or a change of its ball unsettles it (this move included)
  const double before = ball_min_cached(v);
  if (before >= params_.smooth_below) return false;
  const auto& P = mesh_.points;
  Vec3 sum{};
  double length2 = 0.0;
  int count = 0;
  for (Index t : point_tets_[v])
    for (Index u : mesh_.tets[t])
      if (u != v) {
        sum += P[u];
        length2 += squared_distance(P[u], P[v]);
        ++count;
      }
  if (count == 0) return false;
  const Vec3 target = P[v] + params_.phi * (sum / static_cast<double>(count) - P[v]);
  // Converged: the relaxation would only creep on (phi < 1 never quite arrives). The
  // local edge is the root mean square of the edges at v.
  const double tolerance = params_.smooth_tolerance;
  if (squared_distance(target, P[v]) < tolerance * tolerance * length2 / count) return false;
  bool valid;
  const double floor = std::min(before, params_.floor_alpha);
  const double after = ball_min_quality(v, target, valid, floor);
  if (!valid || after < floor) return false;
  move_point(v, target);
  return true;
}

bool Improver::smooth_optimise(Index v) {
  // Pattern search on the worst radius ratio of the ball.
  const auto& P = mesh_.points;
  double length = 0.0;
  int count = 0;
  for (Index t : point_tets_[v])
    for (Index u : mesh_.tets[t])
      if (u != v) {
        length += distance(P[u], P[v]);
        ++count;
      }
  if (count == 0) return false;
  double step = 0.1 * length / count;
  bool valid;
  Vec3 best = P[v];
  double best_q = ball_min_quality(v, best, valid);
  const double start_q = best_q;
  static const Vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int it = 0; it < 40 && step > 1e-4 * length / count; ++it) {
    bool improved = false;
    for (const Vec3& d : dirs) {
      const Vec3 trial = best + step * d;
      const double q = ball_min_quality(v, trial, valid, std::nextafter(best_q, HUGE_VAL));
      if (valid && q > best_q) {
        best_q = q;
        best = trial;
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }
  if (best_q <= start_q) return false;
  ball_min_quality(v, best, valid);  // complete, for move_point
  move_point(v, best);
  ++stats_.optimisation_moves;
  return true;
}

}  // namespace crackmesh::volume::detail
