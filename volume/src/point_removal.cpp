// Point removal by edge contraction: an inner point of a bad tet goes onto one of its
// neighbours. The tets around the edge go and the point's other tets take the neighbour
// in its place. This removes a point that no move can place well, such as one wedged
// between two boundary faces at a sharp edge, which smoothing and flips keep.
#include <algorithm>
#include <cmath>

#include "improver.h"

namespace crackmesh::volume::detail {

namespace {

template <class T>
bool meet(const std::vector<T>& a, const std::vector<T>& b) {  // sorted; whether they share an element
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (*i < *j)
      ++i;
    else if (*j < *i)
      ++j;
    else
      return true;
  }
  return false;
}

}  // namespace

// The link of a point: the points, edges and triangles opposite it in its tets (sorted).
struct Improver::Link {
  std::vector<Index> points;
  std::vector<std::array<Index, 2>> edges;
  std::vector<std::array<Index, 3>> triangles;
};

Improver::Link Improver::link_of(Index v, Index skip) const {
  Link l;
  for (Index t : point_tets_[v]) {
    const Tet& k = mesh_.tets[t];
    if (std::find(k.begin(), k.end(), skip) != k.end()) continue;
    std::array<Index, 3> o{};
    int n = 0;
    for (Index u : k)
      if (u != v) o[n++] = u;
    std::sort(o.begin(), o.end());
    l.triangles.push_back(o);
    l.edges.push_back({o[0], o[1]});
    l.edges.push_back({o[0], o[2]});
    l.edges.push_back({o[1], o[2]});
    l.points.insert(l.points.end(), o.begin(), o.end());
  }
  std::sort(l.points.begin(), l.points.end());
  l.points.erase(std::unique(l.points.begin(), l.points.end()), l.points.end());
  std::sort(l.edges.begin(), l.edges.end());
  l.edges.erase(std::unique(l.edges.begin(), l.edges.end()), l.edges.end());
  std::sort(l.triangles.begin(), l.triangles.end());
  return l;
}

bool Improver::remove_point(Index v) {
  // Only points after every boundary point: dropping them keeps the boundary's ids.
  if (fixed_[v] || v <= last_fixed_ || point_tets_[v].empty()) return false;
  const std::vector<Index> ball = point_tets_[v];
  const Index region = mesh_.region[ball[0]];
  double old_worst = HUGE_VAL;
  std::vector<Index> ring;
  for (Index t : ball) {
    if (mesh_.region[t] != region) return false;
    old_worst = std::min(old_worst, static_cast<double>(tet_quality_[t]));
    for (Index u : mesh_.tets[t])
      if (u != v) ring.push_back(u);
  }
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  Index best_w = geometry::NO_INDEX;
  double best = old_worst + 1e-9;
  for (Index w : ring) {
    double worst = HUGE_VAL;
    bool ok = true, any = false;
    for (Index t : ball) {
      Tet k = mesh_.tets[t];
      if (std::find(k.begin(), k.end(), w) != k.end()) continue;  // goes
      std::replace(k.begin(), k.end(), v, w);
      any = true;
      if (!positive(k) || !((worst = std::min(worst, quality(k))) > best)) {
        ok = false;
        break;
      }
    }
    if (!ok || !any || !(worst > best)) continue;
    // The link condition (the mesh stays a manifold): what the links of v and w share is
    // the link of the edge (v, w). Points: each point next to both forms a triangle with
    // them, so it is in a tet of the edge; edges: each edge opposite both is opposite the
    // edge in one of its tets; triangles: none opposite both.
    const Link lv = link_of(v, w), lw = link_of(w, v);
    if (meet(lv.triangles, lw.triangles)) continue;
    std::vector<Index> edge_points;  // the link of (v, w): points and edges
    std::vector<std::array<Index, 2>> edge_edges;
    for (Index t : tets_with(v, w)) {
      std::array<Index, 2> e{};
      int n = 0;
      for (Index u : mesh_.tets[t])
        if (u != v && u != w) e[n++] = u;
      std::sort(e.begin(), e.end());
      edge_edges.push_back(e);
      edge_points.insert(edge_points.end(), e.begin(), e.end());
    }
    std::sort(edge_points.begin(), edge_points.end());
    std::sort(edge_edges.begin(), edge_edges.end());
    // (The links here leave out the tets of the edge, whose parts are the edge's link.)
    bool pinch = false;
    for (Index x : lv.points)
      pinch = pinch || (x != w && std::binary_search(lw.points.begin(), lw.points.end(), x) &&
                        !std::binary_search(edge_points.begin(), edge_points.end(), x));
    for (const auto& e : lv.edges)
      pinch = pinch || (std::binary_search(lw.edges.begin(), lw.edges.end(), e) &&
                        !std::binary_search(edge_edges.begin(), edge_edges.end(), e));
    if (pinch) continue;
    best = worst;
    best_w = w;
  }
  if (best_w == geometry::NO_INDEX) return false;
  for (Index t : ball) {
    Tet k = mesh_.tets[t];
    kill_tet(t);
    if (std::find(k.begin(), k.end(), best_w) != k.end()) continue;
    std::replace(k.begin(), k.end(), v, best_w);
    add_tet(k, region);
  }
  ++stats_.point_removals;
  return true;
}

}  // namespace crackmesh::volume::detail
