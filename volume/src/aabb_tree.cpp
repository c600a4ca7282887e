#include "aabb_tree.h"

#include <cmath>

namespace crackmesh::volume::detail {

std::int32_t AabbTree::allocate() {
  if (!free_.empty()) {
    const std::int32_t n = free_.back();
    free_.pop_back();
    hot_[n] = Hot{};
    cold_[n] = Cold{};
    return n;
  }
  hot_.emplace_back();
  cold_.emplace_back();
  return static_cast<std::int32_t>(hot_.size() - 1);
}

void AabbTree::release(std::int32_t n) { free_.push_back(n); }

// Builds the subtree of `objects` in depth-first order (appending to the node arrays);
// returns its root.
std::int32_t AabbTree::build(std::int32_t* objects, std::int32_t count, std::int32_t parent) {
  const std::int32_t n = static_cast<std::int32_t>(hot_.size());
  hot_.emplace_back();
  cold_.emplace_back();
  cold_[n].parent = parent;
  if (count == 1) {
    hot_[n].child1 = objects[0];
    hot_[n].box = BoxF::outward(object_box_[objects[0]]);
    leaf_of_[objects[0]] = n;
    return n;
  }
  auto centre = [&](std::int32_t o, int axis) { return object_box_[o].lo[axis] + object_box_[o].hi[axis]; };
  Aabb centres{{HUGE_VAL, HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
  for (std::int32_t k = 0; k < count; ++k)
    centres.extend((object_box_[objects[k]].lo + object_box_[objects[k]].hi) * 0.5);
  const Vec3 e = centres.hi - centres.lo;
  const int axis = (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
  const std::int32_t half = count / 2;
  std::nth_element(objects, objects + half, objects + count, [&](std::int32_t a, std::int32_t b) {
    const double ca = centre(a, axis), cb = centre(b, axis);
    return ca != cb ? ca < cb : a < b;
  });
  const std::int32_t left = build(objects, half, n);
  const std::int32_t right = build(objects + half, count - half, n);
  hot_[n].child0 = left;
  hot_[n].child1 = right;
  hot_[n].box = BoxF::merge(hot_[left].box, hot_[right].box);
  cold_[n].height = 1 + std::max(cold_[left].height, cold_[right].height);
  return n;
}

void AabbTree::rebuild() {
  inserts_since_rebuild_ = 0;
  if (root_ == NONE) return;
  std::vector<std::int32_t> objects;
  objects.reserve(leaves_);
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(leaf_of_.size()); ++id)
    if (leaf_of_[id] != NONE) objects.push_back(id);
  hot_.clear();
  cold_.clear();
  free_.clear();
  hot_.reserve(2 * objects.size());
  cold_.reserve(2 * objects.size());
  root_ = build(objects.data(), static_cast<std::int32_t>(objects.size()), NONE);
}

void AabbTree::insert(std::int32_t id, const Aabb& box) {
  if (id >= static_cast<std::int32_t>(leaf_of_.size())) {
    leaf_of_.resize(std::max<std::size_t>(id + 1, leaf_of_.size() * 3 / 2), NONE);
    object_box_.resize(leaf_of_.size());
  }
  object_box_[id] = box;
  if (++inserts_since_rebuild_ > std::max<std::size_t>(2 * leaves_, 1024)) rebuild();
  const std::int32_t leaf = allocate();
  const BoxF fbox = BoxF::outward(box);
  hot_[leaf].box = fbox;
  hot_[leaf].child1 = id;
  leaf_of_[id] = leaf;
  ++leaves_;
  if (root_ == NONE) {
    root_ = leaf;
    return;
  }
  // Descend toward the sibling whose merge costs the least surface area.
  std::int32_t s = root_;
  while (!is_leaf(s)) {
    const Hot& n = hot_[s];
    const double area = n.box.half_area();
    const double merged = BoxF::merge(n.box, fbox).half_area();
    const double cost_here = 2.0 * merged;
    const double inherit = 2.0 * (merged - area);
    double cost[2];
    const std::int32_t children[2] = {n.child0, n.child1};
    for (int k = 0; k < 2; ++k) {
      const Hot& c = hot_[children[k]];
      const double m = BoxF::merge(c.box, fbox).half_area();
      cost[k] = (is_leaf(children[k]) ? m : m - c.box.half_area()) + inherit;
    }
    if (cost_here < cost[0] && cost_here < cost[1]) break;
    s = cost[0] <= cost[1] ? children[0] : children[1];
  }
  // New parent for the sibling and the leaf.
  const std::int32_t old_parent = cold_[s].parent;
  const std::int32_t parent = allocate();
  cold_[parent].parent = old_parent;
  hot_[parent].box = BoxF::merge(hot_[s].box, fbox);
  cold_[parent].height = cold_[s].height + 1;
  hot_[parent].child0 = s;
  hot_[parent].child1 = leaf;
  cold_[s].parent = parent;
  cold_[leaf].parent = parent;
  if (old_parent == NONE) {
    root_ = parent;
  } else {
    Hot& op = hot_[old_parent];
    (op.child0 == s ? op.child0 : op.child1) = parent;
  }
  refit_upward(parent);
}

void AabbTree::remove(std::int32_t id) {
  const std::int32_t leaf = leaf_of_[id];
  leaf_of_[id] = NONE;
  --leaves_;
  if (leaf == root_) {
    root_ = NONE;
    release(leaf);
    return;
  }
  const std::int32_t parent = cold_[leaf].parent;
  const std::int32_t grand = cold_[parent].parent;
  const std::int32_t sibling = hot_[parent].child0 == leaf ? hot_[parent].child1 : hot_[parent].child0;
  if (grand == NONE) {
    root_ = sibling;
    cold_[sibling].parent = NONE;
  } else {
    Hot& g = hot_[grand];
    (g.child0 == parent ? g.child0 : g.child1) = sibling;
    cold_[sibling].parent = grand;
    refit_upward(grand);
  }
  release(parent);
  release(leaf);
}

void AabbTree::refit_upward(std::int32_t n) {
  while (n != NONE) {
    n = balance(n);
    Hot& node = hot_[n];
    node.box = BoxF::merge(hot_[node.child0].box, hot_[node.child1].box);
    cold_[n].height = 1 + std::max(cold_[node.child0].height, cold_[node.child1].height);
    n = cold_[n].parent;
  }
}

// One AVL rotation at `a` when its subtrees' heights differ by more than one; returns the
// node now at a's place.
std::int32_t AabbTree::balance(std::int32_t a) {
  if (is_leaf(a) || cold_[a].height < 2) return a;
  std::int32_t* child_a[2] = {&hot_[a].child0, &hot_[a].child1};
  const std::int32_t diff = cold_[*child_a[1]].height - cold_[*child_a[0]].height;
  if (diff <= 1 && diff >= -1) return a;
  // Rotate the taller child `up` above a.
  const int tall_side = diff > 1 ? 1 : 0;
  const std::int32_t up = *child_a[tall_side];
  const std::int32_t keep = *child_a[1 - tall_side];
  const std::int32_t f = hot_[up].child0, g = hot_[up].child1;
  hot_[up].child0 = a;
  cold_[up].parent = cold_[a].parent;
  cold_[a].parent = up;
  if (cold_[up].parent == NONE) {
    root_ = up;
  } else {
    Hot& p = hot_[cold_[up].parent];
    (p.child0 == a ? p.child0 : p.child1) = up;
  }
  // The taller grandchild stays under `up`, the shorter one moves to a.
  const bool f_taller = cold_[f].height > cold_[g].height;
  const std::int32_t stay = f_taller ? f : g, move = f_taller ? g : f;
  hot_[up].child1 = stay;
  *child_a[tall_side] = move;
  *child_a[1 - tall_side] = keep;
  cold_[move].parent = a;
  hot_[a].box = BoxF::merge(hot_[keep].box, hot_[move].box);
  cold_[a].height = 1 + std::max(cold_[keep].height, cold_[move].height);
  hot_[up].box = BoxF::merge(hot_[a].box, hot_[stay].box);
  cold_[up].height = 1 + std::max(cold_[a].height, cold_[stay].height);
  return up;
}

}  // namespace crackmesh::volume::detail
