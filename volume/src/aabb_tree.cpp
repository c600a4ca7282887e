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

BoxF AabbTree::box_of(std::int32_t ref) const {
  if (ref < 0) return BoxF::outward(object_box_[~ref]);
  return BoxF::merge(nodes_[ref].box[0], nodes_[ref].box[1]);
}

void AabbTree::set_parent(std::int32_t ref, std::int32_t parent) {
  if (ref < 0)
    object_parent_[~ref] = parent;
  else
    nodes_[ref].parent = parent;
}

void AabbTree::replace_child(std::int32_t parent, std::int32_t old_ref, std::int32_t ref, const BoxF& box) {
  if (parent == NONE) {
    root_ = ref;
    return;
  }
  Node& p = nodes_[parent];
  const int k = p.child[0] == old_ref ? 0 : 1;
  p.child[k] = ref;
  p.box[k] = box;
}

// Builds the subtree of `objects` with its nodes in depth-first order (appended to
// nodes_); returns its reference.
std::int32_t AabbTree::build(std::int32_t* objects, std::int32_t count, std::int32_t parent) {
  if (count == 1) {
    object_parent_[objects[0]] = parent;
    return ~objects[0];
  }
  const std::int32_t n = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_[n].parent = parent;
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
  Node& node = nodes_[n];
  node.child[0] = left;
  node.child[1] = right;
  node.box[0] = box_of(left);
  node.box[1] = box_of(right);
  node.height = 1 + std::max(height_of(left), height_of(right));
  return n;
}

void AabbTree::rebuild() {
  inserts_since_rebuild_ = 0;
  if (root_ == EMPTY) return;
  std::vector<std::int32_t> objects;
  objects.reserve(objects_);
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(present_.size()); ++id)
    if (present_[id] == IN_TREE) objects.push_back(id);
  nodes_.clear();
  free_.clear();
  nodes_.reserve(objects.size());
  root_ = build(objects.data(), static_cast<std::int32_t>(objects.size()), NONE);
}

void AabbTree::assign(std::span<const Aabb> boxes) {
  const std::size_t n = boxes.size();
  present_.assign(n, IN_TREE);
  recent_.clear();
  recent_next_ = 0;
  recent_slot_.assign(n, -1);
  object_parent_.assign(n, NONE);
  object_box_.assign(boxes.begin(), boxes.end());
  objects_ = n;
  root_ = n == 0 ? EMPTY : 0;  // anything but EMPTY: rebuild() takes the objects in
  rebuild();
  if (n == 0) root_ = EMPTY;
}

void AabbTree::insert(std::int32_t id, const Aabb& box) {
  if (id >= static_cast<std::int32_t>(present_.size())) {
    const std::size_t n = std::max<std::size_t>(id + 1, present_.size() * 3 / 2);
    present_.resize(n, 0);
    object_parent_.resize(n, NONE);
    object_box_.resize(n);
    recent_slot_.resize(n, -1);
  }
  object_box_[id] = box;
  ++objects_;
  const Recent entry{id, BoxF::outward(box)};
  if (recent_.size() < RECENT) {
    recent_slot_[id] = static_cast<std::int32_t>(recent_.size());
    recent_.push_back(entry);
    present_[id] = RECENT_OBJECT;
    return;
  }
  // The ring is full: its oldest object (if still there) goes into the tree.
  const std::size_t slot = recent_next_;
  recent_next_ = (recent_next_ + 1) % RECENT;
  const std::int32_t oldest = recent_[slot].id;
  recent_[slot] = entry;
  recent_slot_[id] = static_cast<std::int32_t>(slot);
  present_[id] = RECENT_OBJECT;
  if (oldest >= 0) insert_in_tree(oldest);
}

void AabbTree::insert_in_tree(std::int32_t id) {
  present_[id] = IN_TREE;
  if (++inserts_since_rebuild_ > std::max<std::size_t>(2 * objects_, 1024)) {
    object_parent_[id] = NONE;
    if (root_ == EMPTY) {
      root_ = ~id;
      inserts_since_rebuild_ = 0;
      return;
    }
    rebuild();  // takes the new object in with the others
    return;
  }
  const Aabb& box = object_box_[id];
  const std::int32_t leaf = ~id;
  if (root_ == EMPTY) {
    root_ = leaf;
    object_parent_[id] = NONE;
    return;
  }
  const BoxF fbox = BoxF::outward(box);
  // Descend toward the sibling whose merge costs the least surface area.
  std::int32_t s = root_;
  BoxF sbox = box_of(root_);
  while (s >= 0) {
    const Node& n = nodes_[s];
    const double area = sbox.half_area();
    const double merged = BoxF::merge(sbox, fbox).half_area();
    const double cost_here = 2.0 * merged;
    const double inherit = 2.0 * (merged - area);
    double cost[2];
    for (int k = 0; k < 2; ++k) {
      const double m = BoxF::merge(n.box[k], fbox).half_area();
      cost[k] = (n.child[k] < 0 ? m : m - n.box[k].half_area()) + inherit;
    }
    if (cost_here < cost[0] && cost_here < cost[1]) break;
    const int k = cost[0] <= cost[1] ? 0 : 1;
    s = n.child[k];
    sbox = n.box[k];
  }
  // New parent for the sibling and the new object.
  const std::int32_t old_parent = parent_of(s);
  const std::int32_t parent = allocate();
  Node& p = nodes_[parent];
  p.parent = old_parent;
  p.child[0] = s;
  p.box[0] = sbox;
  p.child[1] = leaf;
  p.box[1] = fbox;
  p.height = height_of(s) + 1;
  set_parent(s, parent);
  object_parent_[id] = parent;
  replace_child(old_parent, s, parent, BoxF::merge(sbox, fbox));
  refit_upward(old_parent);
}

void AabbTree::remove(std::int32_t id) {
  --objects_;
  if (present_[id] == RECENT_OBJECT) {
    present_[id] = 0;
    recent_[recent_slot_[id]].id = -1;
    return;
  }
  remove_from_tree(id);
}

void AabbTree::remove_from_tree(std::int32_t id) {
  const std::int32_t leaf = ~id;
  const std::int32_t parent = object_parent_[id];
  present_[id] = 0;
  if (parent == NONE) {
    root_ = EMPTY;
    return;
  }
  const Node& p = nodes_[parent];
  const int k = p.child[0] == leaf ? 1 : 0;  // the sibling's slot
  const std::int32_t sibling = p.child[k];
  const BoxF sibling_box = p.box[k];
  const std::int32_t grand = p.parent;
  set_parent(sibling, grand);
  replace_child(grand, parent, sibling, sibling_box);
  free_.push_back(parent);
  refit_upward(grand);
}

// From node n up toward the root: rebalance, then refresh height and the box the parent
// keeps for it. It stops at the first node where none of the three changed (no rotation,
// same height, same box): then nothing above it changes either.
void AabbTree::refit_upward(std::int32_t n) {
  while (n != NONE) {
    const std::int32_t at = balance(n);
    Node& node = nodes_[at];
    const std::int32_t height = 1 + std::max(height_of(node.child[0]), height_of(node.child[1]));
    bool changed = at != n || height != node.height;
    node.height = height;
    const std::int32_t p = node.parent;
    if (p != NONE) {
      Node& pn = nodes_[p];
      BoxF& kept = pn.box[pn.child[0] == at ? 0 : 1];
      const BoxF box = BoxF::merge(node.box[0], node.box[1]);
      for (int k = 0; k < 3; ++k) changed |= kept.lo[k] != box.lo[k] || kept.hi[k] != box.hi[k];
      kept = box;
    }
    if (!changed) return;
    n = p;
  }
}

// One AVL rotation at node `a` when its subtrees' heights differ by more than one;
// returns the node now at a's place.
std::int32_t AabbTree::balance(std::int32_t a) {
  Node& na = nodes_[a];
  const std::int32_t diff = height_of(na.child[1]) - height_of(na.child[0]);
  if (diff <= 1 && diff >= -1) return a;
  // Rotate the taller child `up` (a node: its height is at least 2) above a.
  const int tall = diff > 1 ? 1 : 0;
  const std::int32_t up = na.child[tall];
  const std::int32_t keep = na.child[1 - tall];
  const BoxF keep_box = na.box[1 - tall];
  Node& nu = nodes_[up];
  // The taller grandchild stays under `up`, the shorter one moves to a.
  const int stay_k = height_of(nu.child[0]) > height_of(nu.child[1]) ? 0 : 1;
  const std::int32_t stay = nu.child[stay_k], move = nu.child[1 - stay_k];
  const BoxF stay_box = nu.box[stay_k], move_box = nu.box[1 - stay_k];
  const std::int32_t grand = na.parent;

  na.child[tall] = move;
  na.box[tall] = move_box;
  na.child[1 - tall] = keep;
  na.box[1 - tall] = keep_box;
  na.parent = up;
  na.height = 1 + std::max(height_of(keep), height_of(move));
  set_parent(move, a);

  nu.child[0] = a;
  nu.box[0] = BoxF::merge(keep_box, move_box);
  nu.child[1] = stay;
  nu.box[1] = stay_box;
  nu.parent = grand;
  nu.height = 1 + std::max(na.height, height_of(stay));
  replace_child(grand, a, up, BoxF::merge(nu.box[0], nu.box[1]));
  return up;
}

}  // namespace crackmesh::volume::detail
