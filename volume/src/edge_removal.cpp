// Topological improvement: edge removal (the 3-2 flip and its generalisation to rings
// of up to 7 tets; the best triangulation of the ring by dynamic programming, as in
// Shewchuk's "Two discrete optimization algorithms for the topological improvement of
// tetrahedral meshes") and the 2-3 face flip.
#include <algorithm>
#include <cmath>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "improver.h"

namespace crackmesh::volume::detail {
namespace {
constexpr int MAX_RING = 7;
}

bool Improver::remove_edge(Index a, Index b) {
  const std::vector<Index> ring_tets = tets_with(a, b);
  const int m = static_cast<int>(ring_tets.size());
  if (m < 3 || m > MAX_RING) return false;
  const Index region = mesh_.region[ring_tets[0]];
  // Each tet (a, b, u, v) positively oriented contributes the ring edge u -> v.
  Index next[MAX_RING] = {}, from[MAX_RING] = {};
  double old_worst = HUGE_VAL;
  for (int k = 0; k < m; ++k) {
    const Tet& t = mesh_.tets[ring_tets[k]];
    if (mesh_.region[ring_tets[k]] != region) return false;
    Index other[2], n = 0;
    for (Index v : t)
      if (v != a && v != b) other[n++] = v;
    // Orientation of (a, b, u, v) from the tet's own: an even permutation keeps it.
    const auto& P = mesh_.points;
    if (geometry::orient3d(P[a], P[b], P[other[0]], P[other[1]]) < 0) std::swap(other[0], other[1]);
    if (is_boundary_face(a, b, other[0]) || is_boundary_face(a, b, other[1])) return false;
    from[k] = other[0];
    next[k] = other[1];
    old_worst = std::min(old_worst, quality(t));
  }
  // Order the ring: r[0] = from[0], then follow u -> v.
  Index r[MAX_RING];
  r[0] = from[0];
  for (int i = 1; i < m; ++i) {
    int k = 0;
    while (k < m && from[k] != r[i - 1]) ++k;
    if (k == m) return false;  // not a closed ring
    r[i] = next[k];
  }
  {
    int k = 0;
    while (k < m && from[k] != r[m - 1]) ++k;
    if (k == m || next[k] != r[0]) return false;
  }
  // Triangle (i, j, k) of the ring gives tets (r_i, r_j, r_k, b) and (r_i, r_k, r_j, a),
  // the orientation the ring's direction implies; q = their worst quality, -1 if invalid.
  const auto& P = mesh_.points;
  auto tri_quality = [&](int i, int j, int k) {
    const Tet up{r[i], r[j], r[k], b}, down{r[i], r[k], r[j], a};
    if (!positive(up) || !positive(down)) return -1.0;
    return std::min(quality(up), quality(down));
  };
  (void)P;
  // Q[i][j]: best worst quality triangulating the sub-polygon r_i .. r_j (an edge of
  // the polygon when j = i + 1).
  double Q[MAX_RING][MAX_RING];
  int K[MAX_RING][MAX_RING];
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) Q[i][j] = HUGE_VAL, K[i][j] = -1;
  for (int len = 2; len < m; ++len)
    for (int i = 0; i + len < m; ++i) {
      const int j = i + len;
      Q[i][j] = -1.0;
      for (int k = i + 1; k < j; ++k) {
        const double q = std::min({Q[i][k], Q[k][j], tri_quality(i, k, j)});
        if (q > Q[i][j]) Q[i][j] = q, K[i][j] = k;
      }
    }
  if (!(Q[0][m - 1] > old_worst + 1e-9)) return false;
  // Replace the ring.
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::pair<int, int>> stack{{0, m - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const int k = K[i][j];
    triangles.push_back({i, k, j});
    stack.push_back({i, k});
    stack.push_back({k, j});
  }
  for (Index t : ring_tets) kill_tet(t);
  for (const auto& [i, k, j] : triangles) {
    add_tet({r[i], r[k], r[j], b}, region);
    add_tet({r[i], r[j], r[k], a}, region);
  }
  ++stats_.edge_removals;
  return true;
}

bool Improver::flip_face(Index t, int local) {
  const Tet& k = mesh_.tets[t];
  const auto& lf = geometry::TET_FACES[local];
  const Index a = k[lf[0]], b = k[lf[1]], c = k[lf[2]];  // outward from t
  if (is_boundary_face(a, b, c)) return false;
  const Index d = k[local];
  // The tet across: contains a, b, c and another point e.
  Index other = geometry::NO_INDEX, e = geometry::NO_INDEX;
  for (Index u : tets_with(a, b)) {
    if (u == t) continue;
    const Tet& w = mesh_.tets[u];
    if (w[0] != c && w[1] != c && w[2] != c && w[3] != c) continue;
    other = u;
    for (Index v : w)
      if (v != a && v != b && v != c) e = v;
  }
  if (other == geometry::NO_INDEX || mesh_.region[other] != mesh_.region[t]) return false;
  // (a, b, c) is outward from t, so d is on its negative side and e on the positive one;
  // the new tets around edge (d, e):
  const Tet fresh[3] = {{a, b, d, e}, {b, c, d, e}, {c, a, d, e}};
  double worst = HUGE_VAL;
  for (const Tet& f : fresh) {
    if (!positive(f)) return false;
    worst = std::min(worst, quality(f));
  }
  if (!(worst > std::min(quality(k), quality(mesh_.tets[other])) + 1e-9)) return false;
  const Index region = mesh_.region[t];
  kill_tet(t);
  kill_tet(other);
  for (const Tet& f : fresh) add_tet(f, region);
  ++stats_.face_flips;
  return true;
}

}  // namespace crackmesh::volume::detail
