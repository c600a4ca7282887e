#include "aabb_tree.h"

#include <cmath>

namespace crackmesh::volume::detail {

namespace {

constexpr BoxF EMPTY_BOX{{HUGE_VALF, HUGE_VALF, HUGE_VALF}, {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF}};

bool same(const BoxF& a, const BoxF& b) {
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] != b.lo[k] || a.hi[k] != b.hi[k]) return false;
  return true;
}

}  // namespace

std::size_t AabbTree::collect(const Aabb& box, std::vector<std::int32_t>& ids, std::vector<Boxes4>& boxes) const {
  const BoxF q = BoxF::outward(box);
  std::size_t n = 0;
  // Writes the four lanes of `from` at n, n + 1, ...; only the overlapping ones advance n.
  auto emit = [&](const Boxes4& from, const std::int32_t* id, unsigned m) {
    if (n + 4 > ids.size()) {
      ids.resize(2 * n + 64);
      boxes.resize(ids.size() / 4 + 1);
    }
    for (int j = 0; j < 4; ++j) {
      ids[n] = id[j];
      boxes[n / 4].copy(static_cast<int>(n % 4), from, j);
      n += (m >> j) & 1;
    }
  };
  for (std::size_t i = 0; i < RECENT / 4; ++i) {
    const unsigned m = ring_.boxes[i].overlapping(q);
    if (m != 0) emit(ring_.boxes[i], &ring_.id[4 * i], m);
  }
  // The inner nodes on a stack, and the leaves they reach in a list, which is emptied when
  // it fills up and at the end: a node's children are all leaves or all inner nodes (every
  // leaf is as deep as the others), so they go to one or the other without a branch.
  // The stack is popped BATCH nodes at a time: one node at a time, each node's address came
  // from the node before it (through the stack), so their loads waited for each other;
  // a batch's loads overlap. (2: -1%, 4: -3%, 8: -2% of the front on cube_void_l.)
  std::int32_t leaves[LEAVES];
  int nb_leaves = 0;
  auto emit_leaves = [&] {
    for (int k = 0; k < nb_leaves; ++k) {
      const Node& leaf = nodes_[leaves[k]];
      const unsigned m = leaf.overlapping(q);
      for (int i = 0; i < BLOCKS; ++i)
        if (const unsigned mi = (m >> (4 * i)) & 0xFu; mi != 0) emit(leaf.boxes[i], &leaf.child[4 * i], mi);
    }
    nb_leaves = 0;
  };
  if (root_ != NONE && nodes_[root_].leaf) {
    leaves[nb_leaves++] = root_;
  } else if (root_ != NONE) {
    // A batch is taken while it leaves the stack at BATCH_LIMIT - BATCH entries or fewer
    // (k nodes out, at most k WIDTH in); above that, one node at a time, which, as for any
    // depth-first walk, stacks at most WIDTH - 1 entries a level below the node it starts
    // from (see STACK). (The front's queries stack fewer than 32 nodes, nearly always: on
    // cube_void_l, 56 of 7.9 million steps had more.)
    constexpr int BATCH = 4, BATCH_LIMIT = 64;
    std::int32_t stack[BATCH_LIMIT + STACK + WIDTH];  // (+ WIDTH: every child is written, the misses overwritten)
    int top = 0;
    stack[top++] = root_;
    while (top > 0) {
      const int k = top + BATCH * WIDTH <= BATCH_LIMIT ? std::min(top, BATCH) : 1;
      top -= k;
      std::int32_t batch[BATCH];
      for (int i = 0; i < k; ++i) batch[i] = stack[top + i];
      for (int i = 0; i < k; ++i) {
        const Node& node = nodes_[batch[i]];
        const unsigned m = node.overlapping(q);
        const bool to_leaves = node.above_leaves;
        std::int32_t* out = to_leaves ? leaves + nb_leaves : stack + top;
        int added = 0;
        for (int j = 0; j < WIDTH; ++j) {
          out[added] = node.child[j];
          added += (m >> j) & 1;
        }
        nb_leaves += to_leaves ? added : 0;
        top += to_leaves ? 0 : added;
        if (nb_leaves > LEAVES - WIDTH) emit_leaves();
      }
    }
  }
  emit_leaves();
  if (n % 4 != 0)
    for (std::size_t k = n; k % 4 != 0; ++k) boxes[k / 4].clear(static_cast<int>(k % 4));
  return n;
}

void AabbTree::clear_recent() {
  for (std::size_t k = 0; k < RECENT; ++k) ring_.set(k, -1, EMPTY_BOX);
  recent_used_ = 0;
  recent_next_ = 0;
}

std::int32_t AabbTree::allocate(bool leaf, bool above_leaves) {
  std::int32_t n;
  if (!free_.empty()) {
    n = free_.back();
    free_.pop_back();
  } else {
    n = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
  }
  Node& node = nodes_[n];
  for (int k = 0; k < WIDTH; ++k) {
    node.set_box(k, EMPTY_BOX);
    node.child[k] = NONE;
  }
  node.parent = NONE;
  node.slot = 0;
  node.count = 0;
  node.leaf = leaf;
  node.above_leaves = above_leaves;
  return n;
}

void AabbTree::put(std::int32_t n, std::int32_t ref, const BoxF& box) {
  Node& node = nodes_[n];
  const int k = node.count++;
  node.child[k] = ref;
  node.set_box(k, box);
  if (node.leaf) {
    object_node_[ref] = n;
    object_slot_[ref] = static_cast<std::int8_t>(k);
  } else {
    nodes_[ref].parent = n;
    nodes_[ref].slot = static_cast<std::int8_t>(k);
  }
}

void AabbTree::take(std::int32_t n, int k) {
  Node& node = nodes_[n];
  const int last = --node.count;
  if (k != last) {
    const std::int32_t moved = node.child[last];
    node.child[k] = moved;
    node.set_box(k, node.box(last));
    if (node.leaf)
      object_slot_[moved] = static_cast<std::int8_t>(k);
    else
      nodes_[moved].slot = static_cast<std::int8_t>(k);
  }
  node.child[last] = NONE;
  node.set_box(last, EMPTY_BOX);
}

void AabbTree::refit_upward(std::int32_t n) {
  while (n != NONE) {
    const Node& node = nodes_[n];
    const std::int32_t p = node.parent;
    if (p == NONE) return;
    const BoxF b = node.bounds();
    Node& pn = nodes_[p];
    if (same(pn.box(node.slot), b)) return;  // nothing above changes either
    pn.set_box(node.slot, b);
    n = p;
  }
}

void AabbTree::add_entry(std::int32_t n, std::int32_t ref, BoxF box) {
  for (;;) {
    if (nodes_[n].count < WIDTH) {
      put(n, ref, box);
      refit_upward(n);
      return;
    }
    // Split: the WIDTH + 1 entries, ordered by their boxes' centres along the axis where
    // those spread most, are cut in two (at least MIN_FILL each) where the halves have the
    // least surface area together. (The best cut along any of the three axes, as an
    // R*-tree takes it, cost a third more a split, and the front as a whole was 2% slower
    // on cube_void_l and bracket_l, 1.5% on plate_l.)
    std::int32_t refs[WIDTH + 1];
    BoxF boxes[WIDTH + 1];
    for (int k = 0; k < WIDTH; ++k) {
      refs[k] = nodes_[n].child[k];
      boxes[k] = nodes_[n].box(k);
    }
    refs[WIDTH] = ref;
    boxes[WIDTH] = box;
    constexpr int ALL = WIDTH + 1;
    float centre[ALL][3];
    float lo[3] = {HUGE_VALF, HUGE_VALF, HUGE_VALF}, hi[3] = {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
    for (int k = 0; k < ALL; ++k)
      for (int a = 0; a < 3; ++a) {
        centre[k][a] = boxes[k].lo[a] + boxes[k].hi[a];
        lo[a] = std::min(lo[a], centre[k][a]);
        hi[a] = std::max(hi[a], centre[k][a]);
      }
    const float e[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    const int axis = (e[0] >= e[1] && e[0] >= e[2]) ? 0 : (e[1] >= e[2] ? 1 : 2);
    int order[ALL];
    for (int k = 0; k < ALL; ++k) order[k] = k;
    for (int k = 1; k < ALL; ++k) {  // (insertion sort by (centre, entry))
      const int x = order[k];
      int j = k;
      for (; j > 0 && centre[order[j - 1]][axis] > centre[x][axis]; --j) order[j] = order[j - 1];
      order[j] = x;
    }
    BoxF prefix[ALL], suffix[ALL];
    prefix[0] = boxes[order[0]];
    for (int k = 1; k < ALL; ++k) prefix[k] = BoxF::merge(prefix[k - 1], boxes[order[k]]);
    suffix[ALL - 1] = boxes[order[ALL - 1]];
    for (int k = ALL - 2; k >= 0; --k) suffix[k] = BoxF::merge(suffix[k + 1], boxes[order[k]]);
    int best_cut = ALL / 2;
    double best = HUGE_VAL;
    for (int cut = MIN_FILL; cut <= ALL - MIN_FILL; ++cut) {
      const double cost = prefix[cut - 1].half_area() + suffix[cut].half_area();
      if (cost < best) {
        best = cost;
        best_cut = cut;
      }
    }
    bool moves[ALL] = {};
    for (int k = best_cut; k < ALL; ++k) moves[order[k]] = true;
    const bool leaf = nodes_[n].leaf;
    const std::int32_t m = allocate(leaf, nodes_[n].above_leaves);
    Node& node = nodes_[n];
    for (int k = 0; k < WIDTH; ++k) {
      node.child[k] = NONE;
      node.set_box(k, EMPTY_BOX);
    }
    node.count = 0;
    for (int k = 0; k <= WIDTH; ++k) put(moves[k] ? m : n, refs[k], boxes[k]);
    // The halves' bounds are those of the cut.
    const BoxF n_bounds = prefix[best_cut - 1], m_bounds = suffix[best_cut];
    const std::int32_t p = nodes_[n].parent;
    if (p == NONE) {
      // The root split: a new root above the two halves.
      const std::int32_t r = allocate(false, leaf);
      put(r, n, n_bounds);
      put(r, m, m_bounds);
      root_ = r;
      return;
    }
    nodes_[p].set_box(nodes_[n].slot, n_bounds);
    ref = m;
    box = m_bounds;
    n = p;
  }
}

namespace {

// Reorders items[0, n) so that the k smallest by (c[axis], id), a strict order, come
// first, in no particular order: std::nth_element's result, by a quickselect whose
// partition has no branch per item (a branchless Lomuto partition; the comparisons of
// nth_element's partition mispredict about half the time, and the tree's rebuilds spent
// most of their time there). Medians of three; past a budget of rounds, nth_element.
void select_smallest(AabbTree::BuildItem* items, std::size_t n, std::size_t k, int axis) {
  using Item = AabbTree::BuildItem;
  auto less = [axis](const Item& x, const Item& y) {
    return (x.c[axis] < y.c[axis]) | ((x.c[axis] == y.c[axis]) & (x.id < y.id));
  };
  std::size_t lo = 0, hi = n;  // [0, lo) are the smallest, [hi, n) the largest
  int budget = 2 * static_cast<int>(std::bit_width(n)) + 4;
  while (hi - lo > 16) {
    if (k <= lo || k >= hi) return;
    if (budget-- == 0) {
      std::nth_element(items + lo, items + k, items + hi, less);
      return;
    }
    std::size_t a = lo, b = lo + (hi - lo) / 2;
    const std::size_t c = hi - 1;
    if (less(items[b], items[a])) std::swap(a, b);
    if (less(items[c], items[b])) b = less(items[c], items[a]) ? a : c;
    std::swap(items[b], items[hi - 1]);
    const Item pivot = items[hi - 1];
    std::size_t j = lo;
    for (std::size_t i = lo; i + 1 < hi; ++i) {
      const Item x = items[i];
      items[i] = items[j];
      items[j] = x;
      j += less(x, pivot);
    }
    std::swap(items[j], items[hi - 1]);  // [lo, j) < items[j] < (j, hi)
    if (k <= j)
      hi = j;
    else
      lo = j + 1;
  }
  if (k > lo && k < hi) std::sort(items + lo, items + hi, less);
}

}  // namespace

// Builds the subtree of `items` with its nodes in depth-first order (appended to nodes_),
// `height` levels down to its leaves: a node splits its objects, by splits along the
// longest extent of their centres, into as few groups as fit in subtrees one level lower
// (WIDTH^(height - 1) objects each), every group full but the last, so that the leaves
// are full (queries visit fewer nodes than with groups of equal size).
std::int32_t AabbTree::build(BuildItem* items, std::int32_t count, int height, std::int32_t parent, int slot) {
  const std::int32_t n = allocate(height == 1, height == 2);
  nodes_[n].parent = parent;
  nodes_[n].slot = static_cast<std::int8_t>(slot);
  if (height == 1) {
    for (std::int32_t k = 0; k < count; ++k) put(n, items[k].id, items[k].box);
    return n;
  }
  std::int64_t per_child = 1;  // what a subtree one level down holds at most
  for (int h = 1; h < height; ++h) per_child *= WIDTH;
  const int groups = static_cast<int>((count + per_child - 1) / per_child);
  // Split [items, items + count) into `groups` runs, full ones first.
  std::int32_t cut[WIDTH + 1];
  cut[0] = 0;
  cut[groups] = count;
  auto split = [&](auto&& self, int g0, int g1) -> void {
    if (g1 - g0 < 2) return;
    const int gm = (g0 + g1) / 2;
    BuildItem* first = items + cut[g0];
    const std::int32_t size = cut[g1] - cut[g0];
    const std::int32_t half = static_cast<std::int32_t>(std::min<std::int64_t>(size, (gm - g0) * per_child));
    float lo[3] = {HUGE_VALF, HUGE_VALF, HUGE_VALF}, hi[3] = {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
    for (std::int32_t k = 0; k < size; ++k)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], first[k].c[a]);
        hi[a] = std::max(hi[a], first[k].c[a]);
      }
    const float e[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    const int axis = (e[0] >= e[1] && e[0] >= e[2]) ? 0 : (e[1] >= e[2] ? 1 : 2);
    select_smallest(first, static_cast<std::size_t>(size), static_cast<std::size_t>(half), axis);
    cut[gm] = cut[g0] + half;
    self(self, g0, gm);
    self(self, gm, g1);
  };
  split(split, 0, groups);
  for (int g = 0; g < groups; ++g) {
    const std::int32_t c = build(items + cut[g], cut[g + 1] - cut[g], height - 1, n, g);
    Node& node = nodes_[n];
    node.child[g] = c;
    node.set_box(g, nodes_[c].bounds());
    node.count = static_cast<std::int8_t>(g + 1);
  }
  return n;
}

// (The build orders records of centre, id and box side by side: ordering ids, it read
// their boxes at random.) The objects and their boxes are those of the leaves, and
// `extra` when given (an object on its way in).
void AabbTree::rebuild(const BoxF* extra, std::int32_t extra_id) {
  std::vector<BuildItem> items;
  items.reserve(in_tree_);
  if (root_ != NONE) {
    std::vector<std::int32_t> stack{root_};
    while (!stack.empty()) {
      const Node& node = nodes_[stack.back()];
      stack.pop_back();
      for (int k = 0; k < node.count; ++k)
        if (node.leaf)
          items.push_back(BuildItem::of(node.child[k], node.box(k)));
        else
          stack.push_back(node.child[k]);
    }
  }
  if (extra) items.push_back(BuildItem::of(extra_id, *extra));
  build_from(items);
}

void AabbTree::build_from(std::vector<BuildItem>& items) {
  inserts_since_rebuild_ = 0;
  nodes_.clear();
  free_.clear();
  root_ = NONE;
  if (items.empty()) return;
  const auto count = static_cast<std::int32_t>(items.size());
  int height = 1;
  for (std::int64_t capacity = WIDTH; capacity < count; capacity *= WIDTH) ++height;
  nodes_.reserve(items.size() / 2 + 16);
  root_ = build(items.data(), count, height, NONE, 0);
}

void AabbTree::assign(std::span<const Aabb> boxes) {
  const std::size_t n = boxes.size();
  present_.assign(n, IN_TREE);
  clear_recent();
  recent_slot_.assign(n, -1);
  object_node_.assign(n, NONE);
  object_slot_.assign(n, 0);
  objects_ = n;
  in_tree_ = n;
  std::vector<BuildItem> items(n);
  for (std::size_t k = 0; k < n; ++k) items[k] = BuildItem::of(static_cast<std::int32_t>(k), BoxF::outward(boxes[k]));
  build_from(items);
}

void AabbTree::reserve(std::size_t n) {
  present_.reserve(n);
  object_node_.reserve(n);
  object_slot_.reserve(n);
  recent_slot_.reserve(n);
}

void AabbTree::insert(std::int32_t id, const Aabb& box) {
  if (id >= static_cast<std::int32_t>(present_.size())) {
    const std::size_t n = std::max<std::size_t>(id + 1, present_.size() * 3 / 2);
    present_.resize(n, 0);
    object_node_.resize(n, NONE);
    object_slot_.resize(n, 0);
    recent_slot_.resize(n, -1);
  }
  const BoxF fbox = BoxF::outward(box);
  ++objects_;
  if (recent_used_ < RECENT) {
    recent_slot_[id] = static_cast<std::int32_t>(recent_used_);
    ring_.set(recent_used_++, id, fbox);
    present_[id] = RECENT_OBJECT;
    return;
  }
  // The ring is full: its oldest object (if still there) goes into the tree.
  const std::size_t slot = recent_next_;
  recent_next_ = (recent_next_ + 1) % RECENT;
  const std::int32_t oldest = ring_.id[slot];
  const BoxF oldest_box = ring_.boxes[slot / 4].get(static_cast<int>(slot % 4));
  ring_.set(slot, id, fbox);
  recent_slot_[id] = static_cast<std::int32_t>(slot);
  present_[id] = RECENT_OBJECT;
  if (oldest >= 0) insert_in_tree(oldest, oldest_box);
}

void AabbTree::insert_in_tree(std::int32_t id, const BoxF& fbox) {
  present_[id] = IN_TREE;
  ++in_tree_;
  if (++inserts_since_rebuild_ > std::max<std::size_t>(2 * in_tree_, 1024)) {
    rebuild(&fbox, id);  // takes the new object in with the others
    return;
  }
  if (root_ == NONE) root_ = allocate(true, false);
  // Down to a leaf, through the entry whose box grows least (then the smaller one).
  std::int32_t n = root_;
  while (!nodes_[n].leaf) {
    const Node& node = nodes_[n];
    float area[WIDTH], growth[WIDTH];
    for (int i = 0; i < BLOCKS; ++i) node.boxes[i].growth(fbox, area + 4 * i, growth + 4 * i);
    // (Both are at least zero, so their bits order as they do: one integer key, and a
    // choice the compiler makes without a branch.)
    auto key = [&](int k) {
      return std::uint64_t{std::bit_cast<std::uint32_t>(growth[k])} << 32 | std::bit_cast<std::uint32_t>(area[k]);
    };
    int best = 0;
    std::uint64_t best_key = key(0);
    for (int k = 1; k < node.count; ++k) {
      const std::uint64_t candidate = key(k);
      const bool better = candidate < best_key;
      best = better ? k : best;
      best_key = better ? candidate : best_key;
    }
    n = node.child[best];
  }
  add_entry(n, id, fbox);
}

void AabbTree::remove(std::int32_t id) {
  --objects_;
  if (present_[id] == RECENT_OBJECT) {
    present_[id] = 0;
    ring_.set(static_cast<std::size_t>(recent_slot_[id]), -1, EMPTY_BOX);
    return;
  }
  remove_from_tree(id);
}

void AabbTree::remove_from_tree(std::int32_t id) {
  present_[id] = 0;
  --in_tree_;
  std::int32_t n = object_node_[id];
  take(n, object_slot_[id]);
  // An empty node leaves its parent, up the tree.
  while (nodes_[n].count == 0 && nodes_[n].parent != NONE) {
    const std::int32_t p = nodes_[n].parent;
    take(p, nodes_[n].slot);
    free_.push_back(n);
    n = p;
  }
  refit_upward(n);
  // A root with one inner entry gives way to it.
  while (!nodes_[root_].leaf && nodes_[root_].count == 1) {
    const std::int32_t r = root_;
    root_ = nodes_[r].child[0];
    nodes_[root_].parent = NONE;
    free_.push_back(r);
  }
  if (nodes_[root_].count == 0) {  // (an empty leaf)
    free_.push_back(root_);
    root_ = NONE;
  }
}

}  // namespace crackmesh::volume::detail
