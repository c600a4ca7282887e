// Angle-driven cleanup of a remeshed, patch-tagged triangulation (see cleanup.h).
#include "cleanup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "crackmesh/geometry/quality.h"

namespace crackmesh::surface {
namespace {

using geometry::Index;
using geometry::NO_INDEX;
using geometry::Triangle;
using geometry::Vec3;

constexpr double FLAT_COS = 0.97;  // two triangles count as one flat piece within ~14 degrees
constexpr double EAR_COS = 0.5;    // an ear's flip: the new triangles within 60 degrees of its neighbour

using geometry::edge_key;
double corner_angle(const Vec3& p, const Vec3& q, const Vec3& r) {  // at p
  const Vec3 u = q - p, v = r - p;
  const double d = geometry::norm(u) * geometry::norm(v);
  if (!(d > 0.0)) return 0.0;
  return std::acos(std::clamp(geometry::dot(u, v) / d, -1.0, 1.0));
}

class Cleaner {
 public:
  Cleaner(geometry::SurfaceMesh& mesh, const PatchProjection& onto_patch, const std::set<Index>& frozen,
          const BorderProjection& onto_border, const SizeFunction& size_at)
      : m_(mesh), onto_patch_(onto_patch), frozen_(frozen), onto_border_(onto_border), size_at_(size_at) {
    rebuild();
  }

  // Returns the number of changes.
  std::int64_t flip_pass() {
    std::int64_t changes = 0;
    for (char& bits : settled_) bits |= FLIP_PENDING;
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t) {
      const Triangle& f = m_.triangles[t];
      if (settled(f[0], FLIP) && settled(f[1], FLIP) && settled(f[2], FLIP)) continue;
      // An ear on a patch border (two border edges): its third edge joins two points of
      // one CAD edge, and projection would make it flat on a straight one. Flip it away.
      int border = 0, inner = -1;
      for (int k = 0; k < 3; ++k) {
        if (is_border(m_.triangles[t][k], m_.triangles[t][(k + 1) % 3]))
          ++border;
        else
          inner = k;
      }
      // Only when the ear's middle point lies inside one CAD edge (two patches around it):
      // then its two border edges are pieces of that edge.
      const Index middle = m_.triangles[t][(inner + 2) % 3];
      if (border == 2 && patch_count(middle) == 2 && try_flip(t, inner, true)) {
        ++changes;
        continue;
      }
      for (int k = 0; k < 3; ++k)
        if (try_flip(t, k, false)) {
          ++changes;
          break;
        }
    }
    // Points nothing touched during the pass: every triangle at them was tried (or settled
    // before) with the same neighbours, and failed.
    for (char& bits : settled_)
      if (bits & FLIP_PENDING) bits = static_cast<char>((bits & ~FLIP_PENDING) | FLIP);
    return changes;
  }

  // Chords: an edge inside a patch between two points of one patch border (the points of
  // one CAD edge pair) lies off the face, and once its points are projected onto the CAD
  // edge, its triangles fold against the neighbouring face. Each is flipped toward the
  // point across it that lies inside the patch, when the new triangles face within 60
  // degrees of the triangle holding that point. Returns the number of flips.
  std::int64_t chord_pass() {
    std::int64_t flips = 0;
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t)
      for (int k = 0; k < 3; ++k) {
        const Triangle f = m_.triangles[t];
        const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
        if (is_frozen(t) || !in_several_patches(a) || !in_several_patches(b) || is_border(a, b) || !share_border(a, b))
          continue;
        const auto other = across(t, a, b);
        if (!other) continue;
        const Index d = other->second;
        // Flip toward an inner point only (the new edge c-d must not be a chord again).
        if (in_several_patches(c) && in_several_patches(d)) continue;
        const Index inner_tri = !in_several_patches(d) ? other->first : t;
        const Vec3 reference = normal(m_.triangles[inner_tri]);
        if (has_edge(c, d)) continue;
        const Triangle t1{a, d, c}, t2{b, c, d};
        if (!facing(normal(t1), reference, EAR_COS) || !facing(normal(t2), reference, EAR_COS)) continue;
        const Index u = other->first;
        replace(t, t1);
        replace(u, t2);
        ++flips;
        break;
      }
    return flips;
  }

  // The size wanted at each point: within a patch, at most the patch's target, and
  // growing by at most `grading` per unit distance from the patch's border, where it is
  // the length of the border edges (which remeshing does not coarsen).
  void compute_sizes(const std::map<Index, double>& patch_target, double default_target, double grading) {
    const Index n = static_cast<Index>(m_.points.size());
    size_.assign(n, HUGE_VAL);
    // Border points: the mean length of their border edges.
    std::vector<double> border_sum(n, 0.0);
    std::vector<int> border_count(n, 0);
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = m_.triangles[t][k], b = m_.triangles[t][(k + 1) % 3];
        // (Each edge once: from the first of its triangles.)
        if (!is_border(a, b) || first_on_edge(a, b) != t) continue;
        const double l = geometry::distance(m_.points[a], m_.points[b]);
        border_sum[a] += l;
        border_sum[b] += l;
        ++border_count[a];
        ++border_count[b];
      }
    std::vector<double>& cap = cap_;
    cap.assign(n, HUGE_VAL);
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t) {
      const auto it = patch_target.find(m_.patch[t]);
      const double target = it != patch_target.end() ? it->second : default_target;
      for (Index v : m_.triangles[t]) cap[v] = std::min(cap[v], target);
    }
    if (size_at_)
      for (Index v = 0; v < n; ++v)
        if (!vertex_tris_[v].empty()) cap[v] = std::min(cap[v], size_at_(m_.points[v]));
    on_border_.assign(n, 0);
    for (Index v = 0; v < n; ++v) on_border_[v] = border_count[v] > 0;
    using Item = std::pair<double, Index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (Index v = 0; v < n; ++v) {
      if (border_count[v] > 0)
        size_[v] = std::min(cap[v], border_sum[v] / border_count[v]);
      else if (cap[v] < HUGE_VAL)
        size_[v] = cap[v];
      if (size_[v] < HUGE_VAL) queue.push({size_[v], v});
    }
    while (!queue.empty()) {
      const auto [h, v] = queue.top();
      queue.pop();
      if (h > size_[v]) continue;
      for (Index t : vertex_tris_[v])
        for (Index w : m_.triangles[t]) {
          if (w == v || border_count[w] > 0) continue;
          const double candidate = std::min(cap[w], h + grading * geometry::distance(m_.points[v], m_.points[w]));
          if (candidate < size_[w]) {
            size_[w] = candidate;
            queue.push({candidate, w});
          }
        }
    }
  }

  // The size wanted along edge (a, b): the mean of its ends', and with a size function no
  // more than it asks at the edge's middle.
  double wanted(Index a, Index b) const {
    const double h = 0.5 * (size_[a] + size_[b]);
    return size_at_ ? std::min(h, size_at_(0.5 * (m_.points[a] + m_.points[b]))) : h;
  }

  // Splits edges inside a patch that are longer than 4/3 of the size wanted along them;
  // with a size function and `onto_border`, border edges too (their new point on the CAD
  // edge).
  std::int64_t refine_pass() {
    std::int64_t splits = 0;
    const Index n = static_cast<Index>(m_.triangles.size());
    const bool borders = size_at_ && onto_border_;
    for (Index t = 0; t < n; ++t) {
      const Triangle f = m_.triangles[t];
      int longest = -1;
      double best = 0.0;
      for (int k = 0; k < 3; ++k) {
        const Index a = f[k], b = f[(k + 1) % 3];
        const double l = geometry::distance(m_.points[a], m_.points[b]);
        if (!(l > best && l > (4.0 / 3.0) * wanted(a, b))) continue;
        // Not a chord between two points of one patch border: its midpoint would lie on
        // their CAD edge (flat triangles once projected onto a straight one).
        if (is_border(a, b) ? !borders : (on_border_[a] && on_border_[b] && share_border(a, b))) continue;
        best = l;
        longest = k;
      }
      if (longest >= 0 && !is_frozen(t) && split_edge(t, longest)) ++splits;
    }
    return splits;
  }

  // Removes points inside one patch that sit among bad triangles by collapsing them onto
  // a neighbour, when that raises the smallest angle around them and keeps every triangle
  // flat with its old self (a band narrower than the size takes no point inside it:
  // triangles from border to border are better than any through a point in between).
  // Returns the number of collapses; the removed triangles go at the end of the pass.
  std::int64_t collapse_pass() {
    std::int64_t collapses = 0;
    std::vector<char> dead(m_.triangles.size(), 0);
    for (Index v = 0; v < static_cast<Index>(m_.points.size()); ++v) {
      if (settled(v, COLLAPSE)) continue;
      if (on_border_[v] ? try_border_collapse(v, dead) : try_collapse(v, dead))
        ++collapses;
      else
        settled_[v] |= COLLAPSE;
    }
    if (collapses == 0) return 0;
    geometry::erase_triangles(m_, dead);
    rebuild();
    return collapses;
  }

  // Caps over a border edge: their apex, a point inside their patch, moves onto the CAD
  // edge at the border edge's middle and splits the triangle across the edge.
  std::int64_t cap_pass() {
    if (!onto_border_) return 0;
    std::int64_t snaps = 0;
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t)
      for (int k = 0; k < 3; ++k)
        if (try_snap_apex(t, k) || try_split_under_cap(t, k)) {
          ++snaps;
          break;
        }
    return snaps;
  }

  std::int64_t smooth_pass() {
    std::int64_t moves = 0;
    for (Index v = 0; v < static_cast<Index>(m_.points.size()); ++v) {
      if (settled(v, MOVE)) continue;
      if (on_border_[v] ? try_slide(v) : try_smooth(v)) {
        moved(v);
        ++moves;
      } else {
        settled_[v] |= MOVE;
      }
    }
    return moves;
  }

 private:
  geometry::SurfaceMesh& m_;
  const PatchProjection& onto_patch_;
  const std::set<Index>& frozen_;
  const BorderProjection& onto_border_;
  const SizeFunction& size_at_;
  bool is_frozen(Index t) const { return !frozen_.empty() && frozen_.count(m_.patch[t]) > 0; }
  std::vector<double> size_;     // compute_sizes(), by point
  std::vector<char> on_border_;  // compute_sizes(): the point is on a patch border
  std::vector<double> cap_;      // compute_sizes(): the smallest target of the patches around a point
  std::vector<std::vector<Index>> vertex_tris_;
  // By point, a bit per operation (COLLAPSE, MOVE): its last try at the point changed
  // nothing, and neither its triangles nor their points have changed since, so a new try
  // would fail again. (The link condition of a collapse also looks one ring further; a
  // change there alone does not clear the bit.) FLIP: every flip of the triangles at the
  // point failed, and nothing has changed there since (a change to a triangle, or to the
  // one across any of its edges, touches two of its points at least); a triangle whose
  // three points have it is not tried again. FLIP_PENDING: during a flip pass, nothing has
  // touched the point yet.
  enum : char { COLLAPSE = 1, MOVE = 2, FLIP = 4, FLIP_PENDING = 8 };
  std::vector<char> settled_;

  bool settled(Index v, char op) const { return (settled_[v] & op) != 0; }
  // v has moved: the triangles around it have changed.
  void moved(Index v) {
    for (Index t : vertex_tris_[v])
      for (Index x : m_.triangles[t]) settled_[x] = 0;
  }

  void rebuild() {
    std::vector<char> settled = std::move(settled_);
    vertex_tris_.assign(m_.points.size(), {});
    for (Index t = 0; t < static_cast<Index>(m_.triangles.size()); ++t) add(t);
    settled_ = std::move(settled);
    settled_.resize(m_.points.size(), 0);
  }
  void add(Index t) {
    const Triangle& f = m_.triangles[t];
    for (Index v : f)
      if (static_cast<std::size_t>(v) < settled_.size()) settled_[v] = 0;
    for (int k = 0; k < 3; ++k) {
      if (static_cast<std::size_t>(f[k]) >= vertex_tris_.size()) vertex_tris_.resize(f[k] + 1);
      vertex_tris_[f[k]].push_back(t);
    }
  }
  void remove(Index t) {
    const Triangle& f = m_.triangles[t];
    for (Index v : f) settled_[v] = 0;
    for (int k = 0; k < 3; ++k) {
      auto& vt = vertex_tris_[f[k]];
      vt.erase(std::find(vt.begin(), vt.end(), t));
    }
  }
  void replace(Index t, const Triangle& f) {
    remove(t);
    m_.triangles[t] = f;
    add(t);
  }

  Vec3 normal(const Triangle& f) const {
    return geometry::cross(m_.points[f[1]] - m_.points[f[0]], m_.points[f[2]] - m_.points[f[0]]);
  }
  double min_angle(const Triangle& f) const {
    return geometry::triangle_min_angle(m_.points[f[0]], m_.points[f[1]], m_.points[f[2]]);
  }
  static bool facing(const Vec3& n0, const Vec3& n1, double cos_limit) {
    const double d = geometry::norm(n0) * geometry::norm(n1);
    return d > 0.0 && geometry::dot(n0, n1) >= cos_limit * d;
  }
  static bool same_side(const Vec3& n0, const Vec3& n1) { return facing(n0, n1, FLAT_COS); }
  // The triangles on edge (a, b), found among a's: their count, and the first two in `on`.
  int edge_triangles(Index a, Index b, Index (&on)[2]) const {
    int count = 0;
    for (Index t : vertex_tris_[a]) {
      const Triangle& f = m_.triangles[t];
      if (f[0] != b && f[1] != b && f[2] != b) continue;
      if (count < 2) on[count] = t;
      ++count;
    }
    return count;
  }
  bool has_edge(Index a, Index b) const {
    for (Index t : vertex_tris_[a]) {
      const Triangle& f = m_.triangles[t];
      if (f[0] == b || f[1] == b || f[2] == b) return true;
    }
    return false;
  }
  // The smallest triangle index on edge (a, b), NO_INDEX if none.
  Index first_on_edge(Index a, Index b) const {
    Index first = NO_INDEX;
    for (Index t : vertex_tris_[a]) {
      const Triangle& f = m_.triangles[t];
      if ((f[0] == b || f[1] == b || f[2] == b) && (first == NO_INDEX || t < first)) first = t;
    }
    return first;
  }
  bool is_border(Index a, Index b) const {
    Index on[2];
    if (edge_triangles(a, b, on) != 2) return true;
    return m_.patch[on[0]] != m_.patch[on[1]];
  }
  // Whether the triangles around v lie in more than one patch; how many patches.
  bool in_several_patches(Index v) const {
    const auto& tris = vertex_tris_[v];
    for (Index t : tris)
      if (m_.patch[t] != m_.patch[tris[0]]) return true;
    return false;
  }
  std::size_t patch_count(Index v) const { return in_several_patches(v) ? patches_of(v).size() : 1; }

  // The other triangle on edge (a, b) of t and its vertex off that edge; nullopt unless the
  // edge has exactly two triangles.
  std::optional<std::pair<Index, Index>> across(Index t, Index a, Index b) const {
    Index on[2];
    if (edge_triangles(a, b, on) != 2) return std::nullopt;
    const Index u = on[0] == t ? on[1] : on[0];
    for (Index v : m_.triangles[u])
      if (v != a && v != b) return std::pair{u, v};
    return std::nullopt;
  }

  // Flips edge k of t (from corner k to k+1) when both triangles lie in one patch, are
  // flat together, and the flip raises the smaller minimum angle.
  // `ear`: t is an ear on a patch border (above); the flip is taken whatever the angles,
  // when the new triangles face as its neighbour does.
  bool try_flip(Index t, int k, bool ear) {
    const Triangle f = m_.triangles[t];
    const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    const auto other = across(t, a, b);
    if (!other) return false;
    const auto [u, d] = *other;
    if (m_.patch[u] != m_.patch[t] || is_frozen(t)) return false;
    const Triangle g = m_.triangles[u];
    if (d == c || has_edge(c, d)) return false;
    const Triangle t1{a, d, c}, t2{b, c, d};
    // A flat triangle (its points on one line) has no normal: its neighbour's stands in.
    const double longest2 = std::max({geometry::squared_distance(m_.points[a], m_.points[b]),
                                      geometry::squared_distance(m_.points[b], m_.points[c]),
                                      geometry::squared_distance(m_.points[c], m_.points[a])});
    if (!ear && geometry::norm(normal(f)) <= 1e-9 * longest2) {
      if (!same_side(normal(t1), normal(g)) || !same_side(normal(t2), normal(g))) return false;
      if (!(std::min(min_angle(t1), min_angle(t2)) > min_angle(f) + 1e-3)) return false;
      replace(t, t1);
      replace(u, t2);
      return true;
    }
    if (ear) {
      // Kept, the ear folds onto the neighbouring face once projected: any flip whose
      // triangles face within 60 degrees of the neighbour's is better.
      if (!facing(normal(t1), normal(g), EAR_COS) || !facing(normal(t2), normal(g), EAR_COS)) return false;
      replace(t, t1);
      replace(u, t2);
      return true;
    }
    // In a plane, the diagonal across which the opposite angles (at c and d) sum to less
    // than 180 degrees is the Delaunay one, which has the larger smallest angle: no flip.
    // (The two triangles may fold by up to 14 degrees: a margin of 6.)
    const auto angle_at = [&](Index apex) {
      const Vec3 u = m_.points[a] - m_.points[apex], v = m_.points[b] - m_.points[apex];
      return std::atan2(geometry::norm(geometry::cross(u, v)), geometry::dot(u, v));
    };
    if (angle_at(c) + angle_at(d) < M_PI - 0.1) return false;
    const Vec3 n_old = normal(f) + normal(g);
    if (!same_side(normal(f), normal(g)) || !same_side(normal(t1), n_old) || !same_side(normal(t2), n_old) ||
        !same_side(normal(t1), normal(t2)))
      return false;
    const double before = std::min(min_angle(f), min_angle(g));
    const double after = std::min(min_angle(t1), min_angle(t2));
    if (!(after > before + 1e-3)) return false;
    replace(t, t1);
    replace(u, t2);
    return true;
  }

  // The points joined to v by an edge.
  std::set<Index> ring_of(Index v) const {
    std::set<Index> ring;
    for (Index t : vertex_tris_[v])
      for (Index w : m_.triangles[t])
        if (w != v) ring.insert(w);
    return ring;
  }

  std::set<Index> patches_of(Index v) const {
    std::set<Index> p;
    for (Index t : vertex_tris_[v]) p.insert(m_.patch[t]);
    return p;
  }

  // Whether border points a and b lie on the border between the same two patches.
  bool share_border(Index a, Index b) const {
    const std::set<Index> pa = patches_of(a), pb = patches_of(b);
    int common = 0;
    for (Index p : pa) common += pb.count(p) > 0;
    return common >= 2;
  }

  // Splits edge k of t at its midpoint, in both triangles along it: on their patch's
  // surface inside a patch, on the CAD edge between the two patches on a border. With
  // `must_beat` (radians), only when the four new triangles' smallest angle is above it.
  bool split_edge(Index t, int k, double must_beat = -HUGE_VAL) {
    const Triangle f = m_.triangles[t];
    const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    const auto other = across(t, a, b);
    if (!other) return false;
    const auto [u, d] = *other;
    if (is_frozen(u)) return false;
    const Index m = static_cast<Index>(m_.points.size());
    const Vec3 middle = 0.5 * (m_.points[a] + m_.points[b]);
    const bool border = m_.patch[t] != m_.patch[u];
    Vec3 at = middle;
    if (border) {
      const auto on_edge = onto_border_(m_.patch[t], m_.patch[u], middle);
      if (!on_edge) return false;
      at = *on_edge;
    } else {
      // (A midpoint off the face's trimmed domain, over a hole that the edge cuts across,
      // has no place on the face: no split.)
      const auto on_face = onto_patch_(m_.patch[t], middle);
      if (!on_face) return false;
      at = *on_face;
    }
    // On its surface, the midpoint must leave four proper triangles facing as before:
    // t = (a, b, c) becomes (a, m, c) and (m, b, c), u = (b, a, d) becomes (b, m, d), (m, a, d).
    constexpr double MIN_SPLIT_ANGLE = 1.0 * M_PI / 180.0;
    const Vec3 n_t = normal(f), n_u = normal(m_.triangles[u]);
    const auto& P = m_.points;
    const std::array<std::tuple<Vec3, Vec3, Vec3, Vec3>, 4> pieces = {
        std::tuple{P[a], at, P[c], n_t}, std::tuple{at, P[b], P[c], n_t}, std::tuple{P[b], at, P[d], n_u},
        std::tuple{at, P[a], P[d], n_u}};
    for (const auto& [p0, p1, p2, n] : pieces) {
      const double angle = geometry::triangle_min_angle(p0, p1, p2);
      if (angle < MIN_SPLIT_ANGLE || !(angle > must_beat) || !facing(geometry::cross(p1 - p0, p2 - p0), n, 0.0))
        return false;
    }
    m_.points.push_back(at);
    size_.push_back(size_at_ ? std::min(0.5 * (size_[a] + size_[b]), size_at_(at)) : 0.5 * (size_[a] + size_[b]));
    on_border_.push_back(border ? 1 : 0);
    cap_.push_back(border ? std::min(cap_[a], cap_[b]) : cap_[a]);
    settled_.push_back(0);
    vertex_tris_.resize(m_.points.size());
    // t = (a, b, c); u holds b -> a, so u = (b, a, d) up to rotation.
    replace(t, {a, m, c});
    replace(u, {b, m, d});
    const Index t_new = static_cast<Index>(m_.triangles.size());
    m_.triangles.push_back({m, b, c});
    m_.patch.push_back(m_.patch[t]);
    add(t_new);
    m_.triangles.push_back({m, a, d});
    m_.patch.push_back(m_.patch[u]);
    add(t_new + 1);
    return true;
  }

  // t = (a, b, c), a cap over the border edge k (a, b) whose apex c is on a border itself (a
  // face narrower than its border edges, c on its far side, where c cannot move): the border
  // edge splits at its CAD point, when that raises the smallest angle of t and the triangle
  // across. (The angles of t at a and b stay, so this helps where the triangle across is the
  // worse of the two: on the M6 screw's thread, alpha min 0.002 -> 0.018.)
  bool try_split_under_cap(Index t, int k) {
    constexpr double CAP = 120.0 * M_PI / 180.0;
    const Triangle f = m_.triangles[t];
    const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    const auto& P = m_.points;
    if (!on_border_[c] || !is_border(a, b) || is_frozen(t) || !(corner_angle(P[c], P[a], P[b]) > CAP)) return false;
    const auto other = across(t, a, b);
    if (!other || is_frozen(other->first)) return false;
    return split_edge(t, k, std::min(min_angle(f), min_angle(m_.triangles[other->first])) + 1e-3);
  }

  // t = (a, b, c) with the border edge k (a, b) and its apex c: c moves onto the CAD edge
  // at the middle of (a, b), and the triangle u = (b, a, d) across becomes (b, c, d) and
  // (c, a, d); t goes (it is replaced by the border's new point, see cap_pass).
  bool try_snap_apex(Index t, int k) {
    constexpr double CAP = 120.0 * M_PI / 180.0;
    const Triangle f = m_.triangles[t];
    const Index a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    if (!(corner_angle(m_.points[c], m_.points[a], m_.points[b]) > CAP) || !is_border(a, b) || is_frozen(t))
      return false;
    const auto other = across(t, a, b);
    if (!other || is_frozen(other->first) || on_border_[c]) return false;
    const auto [u, d] = *other;
    const std::vector<Index> tris = vertex_tris_[c];
    for (Index s : tris)
      if (m_.patch[s] != m_.patch[t]) return false;
    for (Index s : vertex_tris_[d])
      for (Index x : m_.triangles[s])
        if (x == c) return false;  // c and d are neighbours already: (c, d) cannot be made
    const auto at = onto_border_(m_.patch[t], m_.patch[u], 0.5 * (m_.points[a] + m_.points[b]));
    if (!at) return false;
    double before = min_angle(m_.triangles[u]);
    for (Index s : tris) before = std::min(before, min_angle(m_.triangles[s]));
    const Vec3 old = m_.points[c];
    std::vector<Vec3> old_normals;
    for (Index s : tris) old_normals.push_back(normal(m_.triangles[s]));
    const Vec3 n_u = normal(m_.triangles[u]);
    m_.points[c] = *at;
    const Triangle u1{b, c, d}, u2{c, a, d};
    double after = std::min(min_angle(u1), min_angle(u2));
    bool ok = same_side(normal(u1), n_u) && same_side(normal(u2), n_u);
    for (std::size_t i = 0; i < tris.size() && ok; ++i) {
      if (tris[i] == t) continue;
      ok = same_side(normal(m_.triangles[tris[i]]), old_normals[i]);
      after = std::min(after, min_angle(m_.triangles[tris[i]]));
    }
    if (!ok || !(after > before + 1e-3)) {
      m_.points[c] = old;
      return false;
    }
    // t becomes u2's place holder: t = (c, a, d) in u's patch, u = (b, c, d).
    const Index patch_u = m_.patch[u];
    moved(c);
    replace(u, u1);
    replace(t, u2);
    m_.patch[t] = patch_u;
    on_border_[c] = 1;
    return true;
  }

  bool try_collapse(Index v, std::vector<char>& dead) {
    constexpr double BAD = 30.0 * M_PI / 180.0;  // only around triangles below this
    const std::vector<Index> tris = vertex_tris_[v];
    if (tris.size() < 3 || on_border_[v]) return false;
    const Index patch = m_.patch[tris[0]];
    double before = M_PI;
    for (Index t : tris) {
      if (m_.patch[t] != patch || dead[t]) return false;
      before = std::min(before, min_angle(m_.triangles[t]));
    }
    if (is_frozen(tris[0]) || !(before < BAD)) return false;
    const std::set<Index> ring = ring_of(v);
    const Index w = best_collapse(v, std::vector<Index>(ring.begin(), ring.end()), before);
    if (w == NO_INDEX) return false;
    collapse(v, w, dead);
    return true;
  }

  // Of `targets`, the neighbour of v whose edge with v collapses (v goes onto it) to the
  // largest smallest angle around v, above `before`; NO_INDEX if none. The two triangles
  // on the edge go; the link condition holds (v and the target have no other common
  // neighbour than their third points, else the collapse pinches the surface), and every
  // triangle left stays flat with its old self.
  Index best_collapse(Index v, const std::vector<Index>& targets, double before) const {
    const std::vector<Index>& tris = vertex_tris_[v];
    const std::set<Index> ring = ring_of(v);
    Index best_w = NO_INDEX;
    double best = before + 1e-3;
    for (Index w : targets) {
      std::vector<Index> gone;
      std::set<Index> thirds;
      for (Index t : tris) {
        const Triangle& f = m_.triangles[t];
        if (f[0] == w || f[1] == w || f[2] == w) {
          gone.push_back(t);
          for (Index x : f)
            if (x != v && x != w) thirds.insert(x);
        }
      }
      if (gone.size() != 2 || thirds.size() != 2) continue;
      std::set<Index> around_w;
      for (Index t : vertex_tris_[w])
        for (Index x : m_.triangles[t]) around_w.insert(x);
      bool pinch = false;
      for (Index x : ring) pinch = pinch || (x != w && !thirds.count(x) && around_w.count(x));
      if (pinch) continue;
      // With a size function, no edge the refinement would split again.
      bool ok = true;
      if (size_at_)
        for (Index x : ring)
          ok = ok && (x == w || !(geometry::distance(m_.points[w], m_.points[x]) > (4.0 / 3.0) * wanted(w, x)));
      double after = M_PI;
      for (Index t : tris) {
        if (!ok) break;
        if (t == gone[0] || t == gone[1]) continue;
        Triangle f = m_.triangles[t];
        for (Index& x : f)
          if (x == v) x = w;
        if (!same_side(normal(f), normal(m_.triangles[t]))) {
          ok = false;
          break;
        }
        after = std::min(after, min_angle(f));
      }
      if (ok && after > best) {
        best = after;
        best_w = w;
      }
    }
    return best_w;
  }

  // v goes onto its neighbour w: the triangles on edge (v, w) are marked dead.
  void collapse(Index v, Index w, std::vector<char>& dead) {
    const std::vector<Index> tris = vertex_tris_[v];
    for (Index t : tris) {
      Triangle f = m_.triangles[t];
      if (f[0] == w || f[1] == w || f[2] == w) {
        remove(t);
        dead[t] = 1;
        continue;
      }
      for (Index& x : f)
        if (x == v) x = w;
      replace(t, f);
    }
  }

  // The point v and its two border neighbours, when v lies inside a CAD edge (on the
  // border of two patches, with two border edges), none of its triangles frozen, and it
  // can go onto that edge (`onto_border`); else nullopt.
  struct EdgePoint {
    Index patch_a, patch_b, end_a, end_b;
  };
  std::optional<EdgePoint> edge_point(Index v) const {
    const std::vector<Index>& tris = vertex_tris_[v];
    if (!onto_border_ || tris.size() < 2) return std::nullopt;
    const std::set<Index> patches = patches_of(v);
    if (patches.size() != 2) return std::nullopt;
    std::vector<Index> ends;
    for (Index t : tris) {
      if (is_frozen(t)) return std::nullopt;
      for (Index w : m_.triangles[t])
        if (w != v && is_border(v, w) && std::find(ends.begin(), ends.end(), w) == ends.end()) ends.push_back(w);
    }
    if (ends.size() != 2) return std::nullopt;
    return EdgePoint{*patches.begin(), *patches.rbegin(), ends[0], ends[1]};
  }

  // A point inside a CAD edge among triangles below 30 degrees collapses onto one of its
  // two border neighbours along the edge, when that raises the smallest angle around it
  // and keeps every triangle flat with its old self, and the border edge it leaves is no
  // longer than 4/3 of the finer target of the two patches. Short border edges next to a
  // CAD vertex or between two close points of one CAD edge go this way.
  bool try_border_collapse(Index v, std::vector<char>& dead) {
    constexpr double BAD = 30.0 * M_PI / 180.0;
    const auto ep = edge_point(v);
    if (!ep) return false;
    double before = M_PI;
    for (Index t : vertex_tris_[v]) {
      if (dead[t]) return false;
      before = std::min(before, min_angle(m_.triangles[t]));
    }
    if (!(before < BAD)) return false;
    if (!(geometry::distance(m_.points[ep->end_a], m_.points[ep->end_b]) <= (4.0 / 3.0) * cap_[v])) return false;
    const Index w = best_collapse(v, std::vector<Index>{ep->end_a, ep->end_b}, before);
    if (w == NO_INDEX) return false;
    collapse(v, w, dead);
    return true;
  }

  // A point inside a CAD edge (on the border of two patches, with two border edges) slides
  // along the edge between its two border neighbours, to where the smallest angle around
  // it is largest, when it is among triangles below 30 degrees and that raises the angle
  // and keeps every triangle flat with its old self. Needs `onto_border`.
  bool try_slide(Index v) {
    constexpr double BAD = 30.0 * M_PI / 180.0;
    const auto ep = edge_point(v);
    if (!ep) return false;
    const std::vector<Index>& tris = vertex_tris_[v];
    double before = M_PI;
    for (Index t : tris) before = std::min(before, min_angle(m_.triangles[t]));
    if (!(before < BAD)) return false;
    const Vec3 old = m_.points[v];
    std::vector<Vec3> old_normals;
    for (Index t : tris) old_normals.push_back(normal(m_.triangles[t]));
    const Vec3 a = m_.points[ep->end_a], b = m_.points[ep->end_b];
    // The smallest angle around v at p, or -1 when a triangle would not stay flat.
    const auto angle_at = [&](const Vec3& p) {
      m_.points[v] = p;
      double after = M_PI;
      for (std::size_t i = 0; i < tris.size(); ++i) {
        if (!same_side(normal(m_.triangles[tris[i]]), old_normals[i])) return -1.0;
        after = std::min(after, min_angle(m_.triangles[tris[i]]));
      }
      return after;
    };
    // The places tried lie on the chord (a, b), lifted off it as v is (the edge's bow
    // there); only the best goes onto the CAD edge (projection is the costly part).
    const Vec3 ab = b - a;
    const double ab2 = geometry::dot(ab, ab);
    if (!(ab2 > 0.0)) return false;
    const Vec3 lift = old - (a + (geometry::dot(old - a, ab) / ab2) * ab);
    double best = before + 1e-3, best_s = -1.0;
    for (const double s : {0.3, 0.4, 0.5, 0.6, 0.7})
      if (const double angle = angle_at(a + s * ab + lift); angle > best) {
        best = angle;
        best_s = s;
      }
    m_.points[v] = old;
    if (best_s < 0.0) return false;
    const auto at = onto_border_(ep->patch_a, ep->patch_b, a + best_s * ab + lift);
    if (at && angle_at(*at) > before + 1e-3) return true;
    m_.points[v] = old;
    return false;
  }

  // A point inside one patch moves toward the centroid of its neighbours, in its tangent
  // plane, when that raises the smallest angle around it and keeps every triangle flat
  // with its old self. Among triangles below 30 degrees, a pattern search in the tangent
  // plane follows (steps from a quarter of the shortest edge around it down to a 32nd),
  // for where the centroid is not the best place (next to a short edge).
  bool try_smooth(Index v) {
    constexpr double BAD = 30.0 * M_PI / 180.0;
    const auto& tris = vertex_tris_[v];
    if (tris.size() < 3) return false;
    const Index patch = m_.patch[tris[0]];
    if (is_frozen(tris[0])) return false;
    Vec3 n{}, centroid{};
    std::set<Index> ring;
    for (Index t : tris) {
      if (m_.patch[t] != patch) return false;
      n += normal(m_.triangles[t]);
      for (Index w : m_.triangles[t])
        if (w != v) ring.insert(w);
    }
    for (Index w : ring) centroid += m_.points[w];
    centroid = centroid / static_cast<double>(ring.size());
    const double len = geometry::norm(n);
    if (!(len > 0.0)) return false;
    n = n / len;
    const Vec3 old = m_.points[v];
    double before = M_PI;
    std::vector<Vec3> old_normals;
    double max_edge2 = 0.0, min_edge2 = HUGE_VAL;
    for (Index w : ring) {
      const double l2 = geometry::squared_distance(m_.points[w], old);
      max_edge2 = std::max(max_edge2, l2);
      min_edge2 = std::min(min_edge2, l2);
    }
    for (Index t : tris) {
      before = std::min(before, min_angle(m_.triangles[t]));
      old_normals.push_back(normal(m_.triangles[t]));
    }
    // The smallest angle around v at p, or -1 when a triangle would not stay flat with its
    // old self (one that was flat, its points on one line, has no normal of its own: the
    // point's mean normal stands in for it).
    const auto angle_at = [&](const Vec3& p) {
      m_.points[v] = p;
      double after = M_PI;
      for (std::size_t i = 0; i < tris.size(); ++i) {
        const Vec3& reference = geometry::norm(old_normals[i]) > 1e-9 * max_edge2 ? old_normals[i] : n;
        if (!same_side(normal(m_.triangles[tris[i]]), reference)) return -1.0;
        after = std::min(after, min_angle(m_.triangles[tris[i]]));
      }
      return after;
    };
    const Vec3 step = centroid - old;
    Vec3 best_at = old;
    double best = before + 1e-3;
    if (const double a = angle_at(old + (step - geometry::dot(step, n) * n)); a > best) {
      best = a;
      best_at = m_.points[v];
    }
    if (best < BAD) {
      // Two directions in the tangent plane.
      const Vec3 axis = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      Vec3 e1 = geometry::cross(n, axis);
      e1 = e1 / geometry::norm(e1);
      const Vec3 e2 = geometry::cross(n, e1);
      for (double h = 0.25 * std::sqrt(min_edge2); h > std::sqrt(min_edge2) / 40.0; h *= 0.5)
        for (int moves = 0, moved = 1; moved && moves < 8; ++moves) {
          moved = 0;
          for (const Vec3& d : {e1, -e1, e2, -e2})
            if (const double a = angle_at(best_at + h * d); a > best) {
              best = a;
              best_at = m_.points[v];
              moved = 1;
            }
        }
    }
    if (!(best > before + 1e-3)) {
      m_.points[v] = old;
      return false;
    }
    // Onto the face: a place off its trimmed domain (over a hole near the point) is none,
    // and the triangles must stay as good as before there too.
    const auto on_face = onto_patch_(patch, best_at);
    if (!on_face || !(angle_at(*on_face) > before + 1e-3)) {
      m_.points[v] = old;
      return false;
    }
    return true;
  }
};

}  // namespace

CleanupStats clean_up_triangles(geometry::SurfaceMesh& mesh, const std::map<Index, double>& patch_target,
                                double default_target, const PatchProjection& onto_patch,
                                const CleanupOptions& options) {
  CleanupStats stats;
  Cleaner cleaner(mesh, onto_patch, options.frozen, options.onto_border, options.size_at);
  for (int pass = 0; pass < 8; ++pass) {
    const std::int64_t flips = cleaner.chord_pass();
    stats.flips += flips;
    if (flips == 0) break;
  }
  cleaner.compute_sizes(patch_target, default_target, options.grading);
  // (A size function may ask for several halvings first: more rounds.)
  const int passes = options.size_at ? 2 * options.passes : options.passes;
  for (int pass = 0; pass < passes; ++pass) {
    const std::int64_t refined = cleaner.refine_pass();
    stats.refinements += refined;
    const std::int64_t flips = cleaner.flip_pass();
    const std::int64_t collapses = cleaner.collapse_pass() + cleaner.cap_pass();
    const std::int64_t moves = cleaner.smooth_pass();
    stats.flips += flips;
    stats.collapses += collapses;
    stats.moves += moves;
    if (refined + flips + collapses + moves == 0) break;
  }
  if (!options.keep_unused_points) geometry::drop_unused_points(mesh);  // those collapses left
  return stats;
}

}  // namespace crackmesh::surface
