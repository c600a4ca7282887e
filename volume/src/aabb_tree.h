// Private: a dynamic bounding-volume hierarchy of axis-aligned boxes, for the live front.
//
// Objects (front faces or front points, by id) are inserted and removed as the front
// moves; a box query reports every object whose box touches the query box (inclusive
// bounds, so touching counts). Insertion picks the sibling that least increases the
// surface area, and the tree is kept balanced with AVL rotations, so every operation
// costs O(log n) whatever the size distribution of the objects (a uniform grid would not
// cope with the 100:1 gradings of crack meshes).
//
// Nodes live in one array with a free list; a leaf stores its object id. Incremental
// insertion slowly degrades the hierarchy while the front sweeps through space, so the
// internal nodes are rebuilt top-down (median splits) whenever as many objects have been
// inserted as the tree holds; leaf handles stay valid across rebuilds.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "crackmesh/geometry/vec3.h"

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

class AabbTree {
 public:
  static constexpr std::int32_t NONE = -1;

  // Inserts object `id` with box `box`; returns the leaf handle to remove it with.
  std::int32_t insert(std::int32_t id, const Aabb& box);
  void remove(std::int32_t leaf);
  std::size_t size() const { return leaves_; }

  // Calls visit(id) for every object whose box overlaps `box`, until visit returns
  // false; visit may take (id) or (id, object box). It may not modify the tree.
  // Returns false when stopped early.
  template <class Visit>
  bool query(const Aabb& box, Visit&& visit) const {
    if (root_ == NONE) return true;
    stack_.clear();
    stack_.push_back(root_);
    while (!stack_.empty()) {
      const std::int32_t n = stack_.back();
      stack_.pop_back();
      const Node& node = nodes_[n];
      if (!node.box.overlaps(box)) continue;
      if (node.child[0] == NONE) {
        if constexpr (std::is_invocable_v<Visit, std::int32_t, const Aabb&>) {
          if (!visit(node.object, node.box)) return false;
        } else {
          if (!visit(node.object)) return false;
        }
      } else {
        stack_.push_back(node.child[0]);
        stack_.push_back(node.child[1]);
      }
    }
    return true;
  }

 private:
  struct Node {
    Aabb box;
    std::int32_t parent = NONE;
    std::int32_t child[2] = {NONE, NONE};
    std::int32_t height = 0;  // 0 for a leaf
    std::int32_t object = NONE;
  };

  std::int32_t allocate();
  std::int32_t build(std::int32_t* leaves, std::int32_t count);
  void rebuild();
  void release(std::int32_t n);
  std::int32_t balance(std::int32_t a);
  void refit_upward(std::int32_t n);

  std::vector<Node> nodes_;
  std::vector<std::int32_t> free_;
  std::int32_t root_ = NONE;
  std::size_t leaves_ = 0;
  std::size_t inserts_since_rebuild_ = 0;
  mutable std::vector<std::int32_t> stack_;
};

}  // namespace crackmesh::volume::detail
