#include "aabb_tree.h"

#include <cmath>

namespace crackmesh::volume::detail {

std::int32_t AabbTree::allocate() {
  if (!free_.empty()) {
    const std::int32_t n = free_.back();
    free_.pop_back();
    nodes_[n] = Node{};
    return n;
  }
  nodes_.emplace_back();
  return static_cast<std::int32_t>(nodes_.size() - 1);
}

void AabbTree::release(std::int32_t n) { free_.push_back(n); }

// Builds the subtree of `objects` into `out` in depth-first order; returns its root.
std::int32_t AabbTree::build(std::vector<Node>& out, std::int32_t* objects, std::int32_t count, std::int32_t parent) {
  const std::int32_t n = static_cast<std::int32_t>(out.size());
  out.emplace_back();
  out[n].parent = parent;
  if (count == 1) {
    out[n].object = objects[0];
    out[n].box = object_box_[objects[0]];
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
  const std::int32_t left = build(out, objects, half, n);
  const std::int32_t right = build(out, objects + half, count - half, n);
  out[n].child[0] = left;
  out[n].child[1] = right;
  out[n].box = Aabb::merge(out[left].box, out[right].box);
  out[n].height = 1 + std::max(out[left].height, out[right].height);
  return n;
}

void AabbTree::rebuild() {
  inserts_since_rebuild_ = 0;
  if (root_ == NONE) return;
  std::vector<std::int32_t> objects;
  objects.reserve(leaves_);
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(leaf_of_.size()); ++id)
    if (leaf_of_[id] != NONE) objects.push_back(id);
  std::vector<Node> fresh;
  fresh.reserve(2 * objects.size());
  root_ = build(fresh, objects.data(), static_cast<std::int32_t>(objects.size()), NONE);
  nodes_ = std::move(fresh);
  free_.clear();
}

void AabbTree::insert(std::int32_t id, const Aabb& box) {
  if (id >= static_cast<std::int32_t>(leaf_of_.size())) {
    leaf_of_.resize(std::max<std::size_t>(id + 1, leaf_of_.size() * 3 / 2), NONE);
    object_box_.resize(leaf_of_.size());
  }
  object_box_[id] = box;
  if (++inserts_since_rebuild_ > std::max<std::size_t>(leaves_, 1024)) {
    leaf_of_[id] = NONE;
    rebuild();
  }
  const std::int32_t leaf = allocate();
  nodes_[leaf].box = box;
  nodes_[leaf].object = id;
  leaf_of_[id] = leaf;
  ++leaves_;
  if (root_ == NONE) {
    root_ = leaf;
    return;
  }
  // Descend toward the sibling whose merge costs the least surface area.
  std::int32_t s = root_;
  while (nodes_[s].child[0] != NONE) {
    const Node& n = nodes_[s];
    const double area = n.box.half_area();
    const double merged = Aabb::merge(n.box, box).half_area();
    const double cost_here = 2.0 * merged;
    const double inherit = 2.0 * (merged - area);
    double cost[2];
    for (int k = 0; k < 2; ++k) {
      const Node& c = nodes_[n.child[k]];
      const double m = Aabb::merge(c.box, box).half_area();
      cost[k] = (c.child[0] == NONE ? m : m - c.box.half_area()) + inherit;
    }
    if (cost_here < cost[0] && cost_here < cost[1]) break;
    s = cost[0] <= cost[1] ? n.child[0] : n.child[1];
  }
  // New parent for the sibling and the leaf.
  const std::int32_t old_parent = nodes_[s].parent;
  const std::int32_t parent = allocate();
  nodes_[parent].parent = old_parent;
  nodes_[parent].box = Aabb::merge(nodes_[s].box, box);
  nodes_[parent].height = nodes_[s].height + 1;
  nodes_[parent].child[0] = s;
  nodes_[parent].child[1] = leaf;
  nodes_[s].parent = parent;
  nodes_[leaf].parent = parent;
  if (old_parent == NONE) {
    root_ = parent;
  } else {
    Node& op = nodes_[old_parent];
    op.child[op.child[0] == s ? 0 : 1] = parent;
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
  const std::int32_t parent = nodes_[leaf].parent;
  const std::int32_t grand = nodes_[parent].parent;
  const std::int32_t sibling = nodes_[parent].child[0] == leaf ? nodes_[parent].child[1] : nodes_[parent].child[0];
  if (grand == NONE) {
    root_ = sibling;
    nodes_[sibling].parent = NONE;
  } else {
    Node& g = nodes_[grand];
    g.child[g.child[0] == parent ? 0 : 1] = sibling;
    nodes_[sibling].parent = grand;
    refit_upward(grand);
  }
  release(parent);
  release(leaf);
}

void AabbTree::refit_upward(std::int32_t n) {
  while (n != NONE) {
    n = balance(n);
    Node& node = nodes_[n];
    const Node& a = nodes_[node.child[0]];
    const Node& b = nodes_[node.child[1]];
    node.height = 1 + std::max(a.height, b.height);
    node.box = Aabb::merge(a.box, b.box);
    n = node.parent;
  }
}

// One AVL rotation at `a` when its subtrees' heights differ by more than one; returns the
// node now at a's place.
std::int32_t AabbTree::balance(std::int32_t a) {
  Node& A = nodes_[a];
  if (A.child[0] == NONE || A.height < 2) return a;
  const std::int32_t diff = nodes_[A.child[1]].height - nodes_[A.child[0]].height;
  if (diff <= 1 && diff >= -1) return a;
  // Rotate the taller child `up` above a.
  const int tall_side = diff > 1 ? 1 : 0;
  const std::int32_t up = A.child[tall_side];
  const std::int32_t keep = A.child[1 - tall_side];
  Node& U = nodes_[up];
  const std::int32_t f = U.child[0], g = U.child[1];
  U.child[0] = a;
  U.parent = A.parent;
  A.parent = up;
  if (U.parent == NONE) {
    root_ = up;
  } else {
    Node& p = nodes_[U.parent];
    p.child[p.child[0] == a ? 0 : 1] = up;
  }
  // The taller grandchild stays under `up`, the shorter one moves to a.
  const bool f_taller = nodes_[f].height > nodes_[g].height;
  const std::int32_t stay = f_taller ? f : g, move = f_taller ? g : f;
  U.child[1] = stay;
  A.child[tall_side] = move;
  A.child[1 - tall_side] = keep;
  nodes_[move].parent = a;
  A.box = Aabb::merge(nodes_[keep].box, nodes_[move].box);
  A.height = 1 + std::max(nodes_[keep].height, nodes_[move].height);
  U.box = Aabb::merge(A.box, nodes_[stay].box);
  U.height = 1 + std::max(A.height, nodes_[stay].height);
  return up;
}

}  // namespace crackmesh::volume::detail
