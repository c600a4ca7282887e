// Private: a dynamic bounding-volume hierarchy of axis-aligned boxes, for the live front.
//
// Objects (front faces or front points, by dense id) are inserted and removed as the
// front moves; a box query reports every object whose box touches the query box
// (inclusive bounds, so touching counts). Insertion picks the sibling that least
// increases the surface area, and the tree is kept balanced with AVL rotations, so each
// operation costs O(log n) whatever the size distribution of the objects (a uniform grid
// would not cope with the 100:1 gradings of crack meshes).
//
// Most front faces live briefly: a tet's new faces are often closed by the next few tets.
// So a new object first waits in a small ring of recent objects, scanned linearly by
// queries, and enters the tree only when RECENT younger objects have come after it;
// an object removed while recent never touches the tree.
//
// Incremental insertion slowly degrades the hierarchy while the front sweeps through
// space, and scatters nodes in memory; so once twice as many objects have been inserted as the
// tree holds, it is rebuilt top-down (median splits) with its nodes laid out in
// depth-first order, which keeps a query's nodes close together in memory.
#pragma once

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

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

  static BoxF outward(const Aabb& b) {
    BoxF f;
    for (int k = 0; k < 3; ++k) {
      f.lo[k] = static_cast<float>(b.lo[k]);
      if (static_cast<double>(f.lo[k]) > b.lo[k]) f.lo[k] = std::nextafter(f.lo[k], -HUGE_VALF);
      f.hi[k] = static_cast<float>(b.hi[k]);
      if (static_cast<double>(f.hi[k]) < b.hi[k]) f.hi[k] = std::nextafter(f.hi[k], HUGE_VALF);
    }
    return f;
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

class AabbTree {
 public:
  // Inserts object `id` (>= 0, not in the tree) with box `box`.
  void insert(std::int32_t id, const Aabb& box);
  // Removes object `id` (in the tree).
  void remove(std::int32_t id);
  // Replaces the content by objects 0..n-1 with boxes `boxes`, built top-down at once
  // (for a fixed set: cheaper and tighter than n insertions).
  void assign(std::span<const Aabb> boxes);
  std::size_t size() const { return objects_; }

  // Calls visit(id) or visit(id, box) for every object whose box overlaps `box`, until
  // visit returns false; the box passed is the object's, rounded outward to single precision. `visit` may not modify
  // the tree. Returns false when stopped. (Pruning is conservative in single precision: an object whose box only nearly
  // touches may be reported too.)
  template <class Visit>
  bool query(const Aabb& box, Visit&& visit) const {
    const BoxF q = BoxF::outward(box);
    auto report = [&](std::int32_t ref, const BoxF& fbox) {
      const std::int32_t id = ~ref;
      if constexpr (std::is_invocable_v<Visit, std::int32_t, const BoxF&>)
        return visit(id, fbox);
      else
        return visit(id);
    };
    for (const Recent& r : recent_)
      if (r.id >= 0 && r.box.overlaps(q) && !report(~r.id, r.box)) return false;
    if (root_ == EMPTY) return true;
    if (root_ < 0) {
      const BoxF b = BoxF::outward(object_box_[~root_]);
      return !b.overlaps(q) || report(root_, b);
    }
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = root_;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      for (int k = 1; k >= 0; --k) {
        if (!node.box[k].overlaps(q)) continue;
        const std::int32_t c = node.child[k];
        if (c >= 0) {
          __builtin_prefetch(&nodes_[c]);
          stack[top++] = c;
        } else if (!report(c, node.box[k])) {
          return false;
        }
      }
    }
    return true;
  }

 private:
  // A reference to a subtree: a node index (>= 0), an object ~id (< 0), or EMPTY.
  static constexpr std::int32_t EMPTY = INT32_MIN;
  static constexpr std::int32_t NONE = -1;  // no parent node

  // An internal node holds its children's boxes, so a query decides which children to
  // enter without reading them, and objects are reported from their parent: one cache
  // line a node.
  struct alignas(64) Node {
    BoxF box[2];
    std::int32_t child[2] = {EMPTY, EMPTY};
    std::int32_t parent = NONE;
    std::int32_t height = 1;  // objects have height 0
  };

  static constexpr std::size_t RECENT = 64;
  struct Recent {
    std::int32_t id;  // -1: removed
    BoxF box;
  };

  void insert_in_tree(std::int32_t id);
  void remove_from_tree(std::int32_t id);
  std::int32_t allocate();
  BoxF box_of(std::int32_t ref) const;
  std::int32_t height_of(std::int32_t ref) const { return ref < 0 ? 0 : nodes_[ref].height; }
  std::int32_t parent_of(std::int32_t ref) const { return ref < 0 ? object_parent_[~ref] : nodes_[ref].parent; }
  void set_parent(std::int32_t ref, std::int32_t parent);
  // In `parent` (or at the root when NONE), the child `old_ref` becomes `ref` with box `box`.
  void replace_child(std::int32_t parent, std::int32_t old_ref, std::int32_t ref, const BoxF& box);
  std::int32_t balance(std::int32_t a);
  void refit_upward(std::int32_t n);
  void rebuild();
  std::int32_t build(std::int32_t* objects, std::int32_t count, std::int32_t parent);

  BigVector<Node> nodes_;
  std::vector<std::int32_t> free_;
  BigVector<std::int32_t> object_parent_;  // object id -> parent node (NONE at the root)
  BigVector<char> present_;                // object id -> IN_TREE, RECENT_OBJECT or 0
  BigVector<std::int32_t> recent_slot_;    // object id -> its slot in recent_ (while recent)
  std::vector<Recent> recent_;               // a ring: recent_next_ is the oldest slot
  std::size_t recent_next_ = 0;
  static constexpr char IN_TREE = 1, RECENT_OBJECT = 2;
  BigVector<Aabb> object_box_;  // object id -> exact box (valid while present)
  std::int32_t root_ = EMPTY;
  std::size_t objects_ = 0;
  std::size_t inserts_since_rebuild_ = 0;
};

}  // namespace crackmesh::volume::detail
