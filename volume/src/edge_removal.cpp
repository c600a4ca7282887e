// Topological improvement: edge removal (the 3-2 flip and its generalisation to rings
// of up to 7 tets; the best triangulation of the ring by dynamic programming, as in
// Shewchuk's "Two discrete optimization algorithms for the topological improvement of
// tetrahedral meshes"), the 2-3 face flip and its generalisation, multi-face removal.
#include <algorithm>
#include <cmath>

#include "crackmesh/geometry/predicates.h"
#include "crackmesh/geometry/quality.h"
#include "improver.h"

namespace crackmesh::volume::detail {
namespace {
constexpr int MAX_RING = 7;
constexpr int MAX_REMOVED_FACES = 8;  // multi-face removal: at most this many faces (ring of 10)
}  // namespace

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

// Multi-face removal (the inverse of edge removal; Shewchuk, ibid.): faces lying between
// two apexes d and e, each the base of a tet with d and of one with e, form a triangulated
// disk; its 2n tets are replaced by the tets (p, q, d, e) over the disk's boundary edges
// p -> q, around the new edge d-e. Starting from face `local` of t (d = t's own apex), the
// disk grows one face at a time, across the boundary edge whose growth leaves the best worst
// new tet, up to MAX_REMOVED_FACES faces; of the disks met, the one whose worst new tet beats
// the worst removed one by most is taken (one face is the 2-3 flip, done elsewhere). All new
// tets positive and the same boundary as the removed ones: they fill exactly the same space.
bool Improver::remove_faces(Index t, int local) {
  const Tet k = mesh_.tets[t];
  const auto& lf = geometry::TET_FACES[local];
  const Index a = k[lf[0]], b = k[lf[1]], c = k[lf[2]];  // outward from t
  if (is_boundary_face(a, b, c)) return false;
  const Index d = k[local];
  const Index region = mesh_.region[t];
  // The tet over face (p, q, x) (any order) with apex `apex`, or NO_INDEX.
  auto tet_on = [&](Index p, Index q, Index x, Index apex) {
    for (Index u : tets_with(p, q)) {
      const Tet& w = mesh_.tets[u];
      const bool has_x = w[0] == x || w[1] == x || w[2] == x || w[3] == x;
      const bool has_apex = w[0] == apex || w[1] == apex || w[2] == apex || w[3] == apex;
      if (has_x && has_apex) return u;
    }
    return geometry::NO_INDEX;
  };
  Index e = geometry::NO_INDEX;  // the apex across face (a, b, c)
  for (Index u : tets_with(a, b)) {
    if (u == t) continue;
    const Tet& w = mesh_.tets[u];
    if (w[0] != c && w[1] != c && w[2] != c && w[3] != c) continue;
    for (Index v : w)
      if (v != a && v != b && v != c) e = v;
  }
  if (e == geometry::NO_INDEX) return false;
  // The disk: its boundary as directed edges p -> q (the new tets are (p, q, d, e)), the
  // tets it removes, their worst quality.
  struct Disk {
    std::vector<std::pair<Index, Index>> edges;
    std::vector<Index> removed;
    double old_worst = HUGE_VAL;
    double new_worst = -1.0;
  };
  auto new_quality = [&](Index p, Index q) {
    const Tet fresh{p, q, d, e};
    return positive(fresh) ? quality(fresh) : -1.0;
  };
  auto evaluate = [&](Disk& disk) {
    disk.new_worst = HUGE_VAL;
    for (const auto& [p, q] : disk.edges) disk.new_worst = std::min(disk.new_worst, new_quality(p, q));
  };
  Disk disk;
  disk.edges = {{a, b}, {b, c}, {c, a}};
  disk.removed = {t, tet_on(a, b, c, e)};
  if (disk.removed[1] == geometry::NO_INDEX || mesh_.region[disk.removed[1]] != region) return false;
  disk.old_worst = std::min(quality(k), quality(mesh_.tets[disk.removed[1]]));
  evaluate(disk);
  Disk best = disk;
  for (int faces = 1; faces < MAX_REMOVED_FACES; ++faces) {
    // Grow across the boundary edge that gives the best worst new tet.
    Disk next;
    for (std::size_t i = 0; i < disk.edges.size(); ++i) {
      const auto [p, q] = disk.edges[i];
      // The face (q, p, x) beyond p -> q: x shared by a tet on (p, q) with d and one with e.
      for (Index u : tets_with(p, q)) {
        const Tet& w = mesh_.tets[u];
        if (w[0] != d && w[1] != d && w[2] != d && w[3] != d) continue;
        Index x = geometry::NO_INDEX;
        for (Index v : w)
          if (v != p && v != q && v != d) x = v;
        if (x == e || x == geometry::NO_INDEX || is_boundary_face(p, q, x)) continue;
        bool in_disk = false;
        for (const auto& edge : disk.edges) in_disk |= edge.first == x;
        if (in_disk) continue;  // the disk would pinch
        const Index under = tet_on(p, q, x, e);
        if (under == geometry::NO_INDEX || mesh_.region[u] != region || mesh_.region[under] != region) continue;
        Disk grown;
        grown.edges = disk.edges;
        grown.edges[i] = {p, x};
        grown.edges.insert(grown.edges.begin() + static_cast<std::ptrdiff_t>(i) + 1, {x, q});
        grown.removed = disk.removed;
        grown.removed.push_back(u);
        grown.removed.push_back(under);
        grown.old_worst = std::min({disk.old_worst, quality(w), quality(mesh_.tets[under])});
        evaluate(grown);
        if (grown.new_worst > next.new_worst) next = std::move(grown);
      }
    }
    if (next.edges.empty() || next.new_worst <= 0.0) break;
    disk = std::move(next);
    if (disk.new_worst - disk.old_worst > best.new_worst - best.old_worst) best = disk;
  }
  if (best.edges.size() < 4 || !(best.new_worst > best.old_worst + 1e-9)) return false;  // 3 edges: a 2-3 flip
  for (Index u : best.removed) kill_tet(u);
  for (const auto& [p, q] : best.edges) add_tet({p, q, d, e}, region);
  ++stats_.face_removals;
  return true;
}

}  // namespace crackmesh::volume::detail
