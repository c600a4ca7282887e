// The front's box tree (private to volume/) against a brute-force list: random inserts,
// removals and queries (query() and collect()), with objects both in the ring of recent
// ones and in the tree, through node splits and several rebuilds, and after a bulk assign();
// and the overlapping pairs of a bulk-built tree.
#include "../../volume/src/aabb_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using crackmesh::volume::detail::Aabb;
using crackmesh::volume::detail::AabbTree;

Aabb random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> at(0.0, 100.0), extent(0.0, 3.0);
  const crackmesh::geometry::Vec3 lo{at(rng), at(rng), at(rng)};
  return {lo, lo + crackmesh::geometry::Vec3{extent(rng), extent(rng), extent(rng)}};
}

std::vector<Aabb> random_boxes(std::mt19937& rng, std::size_t n) {
  std::vector<Aabb> boxes(n);
  for (Aabb& b : boxes) b = random_box(rng);
  return boxes;
}

std::vector<std::int32_t> query(const AabbTree& tree, const Aabb& box) {
  std::vector<std::int32_t> found;
  tree.query(box, [&](std::int32_t id) {
    found.push_back(id);
    return true;
  });
  std::sort(found.begin(), found.end());
  return found;
}

// Every box overlapping the query must be found; the tree may add boxes that only touch in
// single precision, so those are checked to be within rounding of the query.
void expect_same(const AabbTree& tree, const std::vector<Aabb>& boxes, const std::vector<char>& present,
                 const Aabb& q) {
  const std::vector<std::int32_t> found = query(tree, q);
  // collect() reports the same objects, with their boxes, and empty lanes after them.
  {
    std::vector<std::int32_t> ids;
    std::vector<crackmesh::volume::detail::Boxes4> blocks;
    const std::size_t n = tree.collect(q, ids, blocks);
    std::vector<std::int32_t> collected(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(n));
    for (std::size_t k = 0; k < n; ++k) {
      const auto b = blocks[k / 4].get(static_cast<int>(k % 4));
      const auto want = crackmesh::volume::detail::BoxF::outward(boxes[ids[k]]);
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(b.lo[a], want.lo[a]);
        EXPECT_EQ(b.hi[a], want.hi[a]);
      }
    }
    for (std::size_t k = n; k % 4 != 0; ++k) EXPECT_GT(blocks[k / 4].get(static_cast<int>(k % 4)).lo[0], 1e30f);
    std::sort(collected.begin(), collected.end());
    EXPECT_EQ(collected, found);
  }
  EXPECT_TRUE(std::adjacent_find(found.begin(), found.end()) == found.end()) << "an object reported twice";
  for (std::int32_t id : found) {
    ASSERT_TRUE(present[id]) << "removed object " << id << " reported";
    Aabb grown = q;
    grown.lo -= crackmesh::geometry::Vec3{1e-4, 1e-4, 1e-4};
    grown.hi += crackmesh::geometry::Vec3{1e-4, 1e-4, 1e-4};
    EXPECT_TRUE(boxes[id].overlaps(grown)) << "object " << id << " reported but far from the query";
  }
  for (std::size_t id = 0; id < boxes.size(); ++id) {
    if (!present[id] || !boxes[id].overlaps(q)) continue;
    EXPECT_TRUE(std::binary_search(found.begin(), found.end(), static_cast<std::int32_t>(id)))
        << "object " << id << " missed";
  }
}

TEST(AabbTree, MatchesBruteForceThroughInsertsRemovalsAndRebuilds) {
  std::mt19937 rng(7);
  AabbTree tree;
  const int n = 3000;
  std::vector<Aabb> boxes(n);
  std::vector<char> present(n, 0);
  std::vector<std::int32_t> live;
  std::uniform_int_distribution<int> coin(0, 99);
  for (int step = 0; step < 40000; ++step) {
    const int c = coin(rng);
    if (c < 55 || live.empty()) {
      // Insert a free id (ids are reused, as front faces are).
      std::int32_t id = -1;
      for (int tries = 0; tries < 10 && id < 0; ++tries) {
        const std::int32_t k = std::uniform_int_distribution<std::int32_t>(0, n - 1)(rng);
        if (!present[k]) id = k;
      }
      if (id < 0) continue;
      boxes[id] = random_box(rng);
      tree.insert(id, boxes[id]);
      present[id] = 1;
      live.push_back(id);
    } else if (c < 90) {
      // Remove, often one of the youngest (still in the ring of recent objects).
      const std::size_t k = coin(rng) < 50 ? live.size() - 1 - std::min<std::size_t>(live.size() - 1, coin(rng) % 8)
                                           : std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng);
      const std::int32_t id = live[k];
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
      tree.remove(id);
      present[id] = 0;
    } else {
      Aabb q = random_box(rng);
      q.hi += crackmesh::geometry::Vec3{8, 8, 8};
      expect_same(tree, boxes, present, q);
      if (HasFailure()) return;
    }
    ASSERT_EQ(tree.size(), live.size());
  }
  EXPECT_GT(live.size(), 500u);
  // A query that stops early reports no more than asked.
  int seen = 0;
  EXPECT_FALSE(tree.query(Aabb{{-1, -1, -1}, {200, 200, 200}}, [&](std::int32_t) { return ++seen < 3; }));
  EXPECT_EQ(seen, 3);
}

TEST(AabbTree, AssignBuildsAFixedSet) {
  std::mt19937 rng(11);
  const std::vector<Aabb> boxes = random_boxes(rng, 2000);
  AabbTree tree;
  tree.assign(boxes);
  EXPECT_EQ(tree.size(), boxes.size());
  const std::vector<char> present(boxes.size(), 1);
  for (int k = 0; k < 200; ++k) {
    Aabb q = random_box(rng);
    q.hi += crackmesh::geometry::Vec3{5, 5, 5};
    expect_same(tree, boxes, present, q);
  }
  tree.assign({});
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_TRUE(query(tree, Aabb{{0, 0, 0}, {100, 100, 100}}).empty());
}

// Queries that meet most of a large tree: collect() walks its stack in batches while the
// stack holds 32 nodes or fewer, and node by node past that (50,000 objects, six levels: a
// query over everything stacks some 65).
TEST(AabbTree, LargeQueriesOverALargeTree) {
  std::mt19937 rng(13);
  const std::vector<Aabb> boxes = random_boxes(rng, 50000);
  AabbTree tree;
  tree.assign(boxes);
  const std::vector<char> present(boxes.size(), 1);
  expect_same(tree, boxes, present, Aabb{{-1, -1, -1}, {200, 200, 200}});
  expect_same(tree, boxes, present, Aabb{{-1, -1, -1}, {50, 120, 120}});
  expect_same(tree, boxes, present, Aabb{{20, 20, 20}, {80, 80, 80}});
}

// for_each_overlapping_pair() reports, once each, exactly the pairs that a query with each
// object's box reports (the same single-precision test), on a set of four levels (3,000
// objects, eight a node), and nothing on an empty tree.
TEST(AabbTree, OverlappingPairsMatchQueries) {
  std::mt19937 rng(5);
  std::vector<Aabb> boxes(3000);
  for (Aabb& b : boxes) {  // packed into a cube of 30, where they meet often
    const Aabb r = random_box(rng);
    b.lo = 0.3 * r.lo;
    b.hi = b.lo + (r.hi - r.lo);
  }
  AabbTree tree;
  tree.assign(boxes);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs, expected;
  tree.for_each_overlapping_pair([&](std::int32_t i, std::int32_t j) {
    EXPECT_NE(i, j);
    pairs.push_back({std::min(i, j), std::max(i, j)});
  });
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(boxes.size()); ++i)
    for (std::int32_t j : query(tree, boxes[i]))
      if (j > i) expected.push_back({i, j});
  std::sort(pairs.begin(), pairs.end());
  EXPECT_TRUE(std::adjacent_find(pairs.begin(), pairs.end()) == pairs.end()) << "a pair reported twice";
  EXPECT_EQ(pairs, expected);
  EXPECT_GT(expected.size(), boxes.size());  // the test has pairs to find (3,974 with this seed)
  AabbTree empty;
  empty.assign({});
  empty.for_each_overlapping_pair([](std::int32_t, std::int32_t) { ADD_FAILURE() << "a pair in an empty tree"; });
}

}  // namespace

namespace {

// BoxF::outward rounds each bound to the nearest float on its outer side: the float box
// holds the double one, and no float box strictly inside it does.
TEST(BoxF, OutwardIsTheTightestEnclosingFloatBox) {
  using crackmesh::volume::detail::BoxF;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-140, 100);
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.1, -0.1, 1e-45, -1e-45, 1e-40, -1e-40, 3.0e38, -3.0e38};
  for (int k = 0; k < 20000; ++k) {
    const double v = std::ldexp(unit(rng), exponent(rng));
    values.push_back(v);
    values.push_back(static_cast<float>(v));  // (exact in float: must stay as it is)
  }
  int rounded = 0;
  for (const double v : values) {
    const BoxF f = BoxF::outward({{v, v, v}, {v, v, v}});
    for (int a = 0; a < 3; ++a) {
      ASSERT_LE(static_cast<double>(f.lo[a]), v) << v;
      ASSERT_GE(static_cast<double>(f.hi[a]), v) << v;
      // Tight: the next float inward is past v.
      ASSERT_GT(static_cast<double>(std::nextafter(f.lo[a], HUGE_VALF)), v) << v;
      ASSERT_LT(static_cast<double>(std::nextafter(f.hi[a], -HUGE_VALF)), v) << v;
    }
    rounded += static_cast<double>(f.lo[0]) != v;
  }
  EXPECT_GT(rounded, 10000);  // (most random doubles are not floats: the rounding was tried)
}

}  // namespace
