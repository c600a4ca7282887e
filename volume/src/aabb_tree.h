// Private: a dynamic bounding-volume hierarchy of axis-aligned boxes, for the live front.
//
// Objects (front faces or front points, by dense id) are inserted and removed as the
// front moves; a box query reports every object whose box touches the query box
// (inclusive bounds, so touching counts). The hierarchy is an R-tree of fan-out eight: a
// node keeps its entries' boxes side by side, coordinate by coordinate, in blocks of four,
// so that a query tests four against its box in one vector compare and follows only the
// hits. (A binary tree reports the same objects through about two and a half times as
// many nodes, with a hard-to-predict branch at each child. Fan-out four visits 70 nodes a
// front query on cube_void_l, 47 of them inner ones, for 23 leaves: the front's upper
// levels overlap much; eight made the front 5% faster, and sixteen no faster than eight.)
// Insertion descends toward the entry whose box grows least, and a node that overflows
// splits in two (its entries ordered by their centres along the axis where those spread
// most, cut where the halves have the least surface area together), up to the root,
// so every leaf stays at the same depth: each operation costs O(log n) whatever the size
// distribution of the objects (a uniform grid would not cope with the 100:1 gradings of
// crack meshes).
//
// Most front faces live briefly: a tet's new faces are often closed by the next few tets.
// So a new object first waits in a small ring of recent objects, scanned linearly by
// queries, and enters the tree only when RECENT younger objects have come after it;
// an object removed while recent never touches the tree.
//
// Incremental insertion slowly degrades the hierarchy while the front sweeps through
// space (removals leave nodes part-empty, and boxes that only grew), and scatters nodes in
// memory; so once twice as many objects have been inserted as the tree holds, it is
// rebuilt top-down (splits along the longest extent, into full nodes) with its nodes laid
// out in depth-first order, which keeps a query's nodes close together in memory.
#pragma once

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "crackmesh/geometry/vec3.h"
#include "huge_pages.h"

namespace crackmesh::volume::detail {

using geometry::Vec3;

struct Aabb {
  Vec3 lo, hi;

  static Aabb of(const Vec3& p) { return {p, p}; }
  void extend(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  static Aabb merge(const Aabb& a, const Aabb& b) {
    return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)},
            {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)}};
  }
  bool overlaps(const Aabb& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y && lo.z <= o.hi.z && o.lo.z <= hi.z;
  }
  double half_area() const {
    const Vec3 e = hi - lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

// A box in single precision, rounded outward: it always contains the double box it was
// made from, so pruning with it never loses an object (the exact tests come after).
struct BoxF {
  float lo[3], hi[3];

  // (Written in integer arithmetic, without branches: whether a coordinate rounds the
  // wrong way is a coin toss.)
  static BoxF outward(const Aabb& b) {
    BoxF f;
    for (int k = 0; k < 3; ++k) {
      const float lo = static_cast<float>(b.lo[k]), hi = static_cast<float>(b.hi[k]);
      f.lo[k] = below_if(lo, static_cast<double>(lo) > b.lo[k]);
      f.hi[k] = -below_if(-hi, static_cast<double>(hi) < b.hi[k]);
    }
    return f;
  }
  // std::nextafter(x, -inf) for a finite x when `step`, else x.
  static float below_if(float x, bool step) {
    const auto u = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t negative = u >> 31, zero = (u & 0x7FFFFFFFu) == 0;
    // x > 0: one less; x < 0: one more; x = +-0: the negative denormal nearest zero.
    const std::uint32_t below = (u - 1 + 2 * negative) * (1 - zero) + 0x80000001u * zero;
    return std::bit_cast<float>(u ^ ((u ^ below) & (0u - static_cast<std::uint32_t>(step))));
  }
  static BoxF merge(const BoxF& a, const BoxF& b) {
    BoxF f;
    for (int k = 0; k < 3; ++k) {
      f.lo[k] = std::min(a.lo[k], b.lo[k]);
      f.hi[k] = std::max(a.hi[k], b.hi[k]);
    }
    return f;
  }
  bool overlaps(const BoxF& o) const {
    return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1] && lo[2] <= o.hi[2] &&
           o.lo[2] <= hi[2];
  }
  double half_area() const {
    const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
    return x * y + y * z + z * x;
  }
};

// Four boxes side by side, coordinate by coordinate, so that one vector compare tests
// them all against a query box. An unused lane holds the empty box (lo +inf, hi -inf),
// which overlaps nothing.
struct alignas(16) Boxes4 {
  float lo[3][4];
  float hi[3][4];

  BoxF get(int k) const { return {{lo[0][k], lo[1][k], lo[2][k]}, {hi[0][k], hi[1][k], hi[2][k]}}; }
  void set(int k, const BoxF& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a][k] = b.lo[a];
      hi[a][k] = b.hi[a];
    }
  }
  void clear(int k) { set(k, {{HUGE_VALF, HUGE_VALF, HUGE_VALF}, {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF}}); }
  // Lane k takes lane j of `from`.
  void copy(int k, const Boxes4& from, int j) {
    for (int a = 0; a < 3; ++a) {
      lo[a][k] = from.lo[a][j];
      hi[a][k] = from.hi[a][j];
    }
  }
  // For each lane k: half its box's surface area, area[k], and how much that grows when
  // the box takes in b, grown[k] (single precision: for choosing where to insert).
  void growth(const BoxF& b, float* area, float* grown) const {
#if defined(__SSE2__)
    __m128 e[3], g[3];
    for (int a = 0; a < 3; ++a) {
      const __m128 l = _mm_load_ps(lo[a]), h = _mm_load_ps(hi[a]);
      e[a] = _mm_sub_ps(h, l);
      g[a] = _mm_sub_ps(_mm_max_ps(h, _mm_set1_ps(b.hi[a])), _mm_min_ps(l, _mm_set1_ps(b.lo[a])));
    }
    auto half_area = [](const __m128 (&x)[3]) {
      return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x[0], x[1]), _mm_mul_ps(x[1], x[2])), _mm_mul_ps(x[2], x[0]));
    };
    const __m128 before = half_area(e);
    _mm_storeu_ps(area, before);
    _mm_storeu_ps(grown, _mm_sub_ps(half_area(g), before));
#else
    for (int k = 0; k < 4; ++k) {
      const BoxF box = get(k);
      area[k] = static_cast<float>(box.half_area());
      grown[k] = static_cast<float>(BoxF::merge(box, b).half_area()) - area[k];
    }
#endif
  }
  // Bit k set when box k overlaps q (inclusive bounds).
  unsigned overlapping(const BoxF& q) const {
#if defined(__SSE2__)
    __m128 in = _mm_and_ps(_mm_cmple_ps(_mm_load_ps(lo[0]), _mm_set1_ps(q.hi[0])),
                           _mm_cmpge_ps(_mm_load_ps(hi[0]), _mm_set1_ps(q.lo[0])));
    for (int a = 1; a < 3; ++a)
      in = _mm_and_ps(in, _mm_and_ps(_mm_cmple_ps(_mm_load_ps(lo[a]), _mm_set1_ps(q.hi[a])),
                                     _mm_cmpge_ps(_mm_load_ps(hi[a]), _mm_set1_ps(q.lo[a]))));
    return static_cast<unsigned>(_mm_movemask_ps(in));
#else
    unsigned m = 0;
    for (int k = 0; k < 4; ++k) m |= unsigned(get(k).overlaps(q)) << k;
    return m;
#endif
  }
};

class AabbTree {
 public:
  AabbTree() { clear_recent(); }
  // Inserts object `id` (>= 0, not in the tree) with box `box`.
  void insert(std::int32_t id, const Aabb& box);
  // Removes object `id` (in the tree).
  void remove(std::int32_t id);
  // Replaces the content by objects 0..n-1 with boxes `boxes`, built top-down at once
  // (for a fixed set: cheaper and tighter than n insertions).
  void assign(std::span<const Aabb> boxes);
  // Room for objects with ids below n (reserved, not touched).
  void reserve(std::size_t n);
  std::size_t size() const { return objects_; }

  // An object as the top-down build orders it: its box's lo + hi (twice its centre), its
  // id and its box.
  struct BuildItem {
    float c[3];
    std::int32_t id;
    BoxF box;
    static BuildItem of(std::int32_t id, const BoxF& b) {
      return {{b.lo[0] + b.hi[0], b.lo[1] + b.hi[1], b.lo[2] + b.hi[2]}, id, b};
    }
  };

  // The objects whose boxes overlap `box`, as query() finds them, written out without a
  // branch per object: object k is ids[k], its box lane k % 4 of boxes[k / 4], and the
  // lanes after the last object in its block are empty. The vectors only grow (their
  // sizes are capacity, not the count). Returns the count.
  std::size_t collect(const Aabb& box, std::vector<std::int32_t>& ids, std::vector<Boxes4>& boxes) const;

  // Calls visit(i, j) once for every two objects of the tree (not of the ring of recent
  // ones, which assign() leaves empty) whose boxes overlap, as query() would find them:
  // one walk over pairs of nodes, not a query for each object.
  template <class Visit>
  void for_each_overlapping_pair(Visit&& visit) const {
    if (root_ == NONE) return;
    std::vector<std::pair<std::int32_t, std::int32_t>> stack{{root_, root_}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const Node& na = nodes_[a];
      const Node& nb = nodes_[b];  // (every leaf is as deep as the others: a pair is both leaves or neither)
      for (int i = 0; i < na.count; ++i) {
        unsigned m = nb.overlapping(na.box(i));  // (unused lanes are empty)
        if (a == b) m &= ~((2u << i) - 1);  // within one node: each pair once, the entry itself apart
        for (; m != 0; m &= m - 1) {
          const int j = __builtin_ctz(m);
          if (na.leaf)
            visit(na.child[i], nb.child[j]);
          else
            stack.push_back({na.child[i], nb.child[j]});
        }
        if (a == b && !na.leaf) stack.push_back({na.child[i], na.child[i]});
      }
    }
  }

  // Calls visit(id) for every object whose box overlaps `box`, until visit returns false.
  // `visit` may not modify the tree. Returns false when stopped. (Pruning is conservative
  // in single precision, boxes rounded outward: an object whose box only nearly touches
  // may be reported too.)
  template <class Visit>
  bool query(const Aabb& box, Visit&& visit) const {
    const BoxF q = BoxF::outward(box);
    if (!query_recent(q, visit)) return false;
    if (root_ == NONE) return true;
    std::int32_t stack[STACK];
    int top = 0;
    stack[top++] = root_;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      unsigned m = node.overlapping(q);
      if (node.leaf) {
        for (; m != 0; m &= m - 1)
          if (!visit(node.child[__builtin_ctz(m)])) return false;
        continue;
      }
      for (; m != 0; m &= m - 1) {
        const std::int32_t c = node.child[__builtin_ctz(m)];
        for (std::size_t line = 0; line < sizeof(Node); line += 64)
          __builtin_prefetch(reinterpret_cast<const char*>(&nodes_[c]) + line);
        stack[top++] = c;
      }
    }
    return true;
  }

 private:
  static constexpr int WIDTH = 8;
  static constexpr int BLOCKS = WIDTH / 4;
  static constexpr int MIN_FILL = (WIDTH + 1) * 2 / 5;  // entries a split leaves in each half, at least
  static constexpr std::int32_t NONE = -1;  // no node (no parent, no root)
  // A query stacks at most WIDTH - 1 entries a level. A rebuilt tree of int32 ids has
  // at most 11 levels, and a level is added only when the root splits, which takes more
  // than three times as many inserts as a split one level lower (a half holds MIN_FILL
  // entries or more, and a node splits at WIDTH + 1): the inserts before the next rebuild
  // (fewer than 2^33) add at most 21 levels. 64 levels leave room to spare.
  static constexpr int STACK = 64 * (WIDTH - 1) + 2;
  static constexpr int LEAVES = 128;  // collect()'s list of leaves to read

  // Entries 0..count-1 are used: node ids for an inner node, object ids for a leaf; the
  // unused lanes of `boxes` are empty.
  struct alignas(64) Node {
    Boxes4 boxes[BLOCKS];  // entry k: lane k % 4 of block k / 4
    std::int32_t child[WIDTH];
    std::int32_t parent;
    std::int8_t slot;  // this node's entry in its parent
    std::int8_t count;
    bool leaf;
    bool above_leaves;  // its children are leaves

    BoxF box(int k) const { return boxes[k / 4].get(k % 4); }
    void set_box(int k, const BoxF& b) { boxes[k / 4].set(k % 4, b); }
    // Bit k set when entry k's box overlaps q.
    unsigned overlapping(const BoxF& q) const {
      unsigned m = 0;
      for (int i = 0; i < BLOCKS; ++i) m |= boxes[i].overlapping(q) << (4 * i);
      return m;
    }
    BoxF bounds() const {
      BoxF b = box(0);
      for (int k = 1; k < count; ++k) b = BoxF::merge(b, box(k));
      return b;
    }
  };

  static constexpr std::size_t RECENT = 64;
  // The ring of recent objects, four to a block. A free slot holds id -1 and an empty box.
  struct Ring {
    Boxes4 boxes[RECENT / 4];
    std::int32_t id[RECENT];
    void set(std::size_t k, std::int32_t object, const BoxF& b) {
      id[k] = object;
      boxes[k / 4].set(static_cast<int>(k % 4), b);
    }
  };
  template <class Visit>
  bool query_recent(const BoxF& q, Visit& visit) const {
    for (std::size_t i = 0; i < RECENT / 4; ++i)
      for (unsigned m = ring_.boxes[i].overlapping(q); m != 0; m &= m - 1) {
        const int k = __builtin_ctz(m);
        if (!visit(ring_.id[4 * i + static_cast<std::size_t>(k)])) return false;
      }
    return true;
  }

  void clear_recent();
  void insert_in_tree(std::int32_t id, const BoxF& box);
  void remove_from_tree(std::int32_t id);
  std::int32_t allocate(bool leaf, bool above_leaves);
  // Puts entry `ref` (a node, or an object in a leaf) with box `box` into node n, which
  // has room, and records where it went.
  void put(std::int32_t n, std::int32_t ref, const BoxF& box);
  // Adds an entry to node n, splitting n (and its ancestors) when it is full; the boxes
  // above are refreshed.
  void add_entry(std::int32_t n, std::int32_t ref, BoxF box);
  // Takes entry k out of node n (the last entry moves into its place).
  void take(std::int32_t n, int k);
  // From node n up: the box each parent keeps for its child, while it changes.
  void refit_upward(std::int32_t n);
  void rebuild(const BoxF* extra = nullptr, std::int32_t extra_id = -1);
  void build_from(std::vector<BuildItem>& items);
  // Builds a subtree of `count` objects with leaves `height` levels down (1: a leaf),
  // its nodes appended in depth-first order; returns its root.
  std::int32_t build(BuildItem* items, std::int32_t count, int height, std::int32_t parent, int slot);

  BigVector<Node> nodes_;
  std::vector<std::int32_t> free_;
  BigVector<std::int32_t> object_node_;  // object id -> its leaf (while in the tree)
  BigVector<std::int8_t> object_slot_;   // object id -> its entry there
  BigVector<char> present_;              // object id -> IN_TREE, RECENT_OBJECT or 0
  BigVector<std::int32_t> recent_slot_;  // object id -> its slot in ring_ (while recent)
  Ring ring_;                            // recent_next_ is the oldest slot once all are used
  std::size_t recent_used_ = 0;          // slots used so far (they fill in order)
  std::size_t recent_next_ = 0;
  static constexpr char IN_TREE = 1, RECENT_OBJECT = 2;
  std::int32_t root_ = NONE;
  std::size_t objects_ = 0;
  std::size_t in_tree_ = 0;
  std::size_t inserts_since_rebuild_ = 0;
};

}  // namespace crackmesh::volume::detail
