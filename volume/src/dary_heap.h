// Private: a max-heap with four children a node, for the front's queue of faces. The
// front's heap holds a few hundred thousand entries, beyond the second-level cache: four
// children a level halve the levels (and the cache misses) of a pop against a binary heap,
// and the four children are adjacent in memory. Same interface and order as
// std::priority_queue (top() is the greatest by operator<).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "huge_pages.h"

namespace crackmesh::volume::detail {

template <class T>
class DaryHeap {
 public:
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const T& top() const { return items_.front(); }

  void push(const T& value) {
    std::size_t i = items_.size();
    items_.push_back(value);
    while (i > 0) {
      const std::size_t parent = (i - 1) / ARITY;
      if (!(items_[parent] < value)) break;
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = value;
  }

  void pop() {
    const T last = items_.back();
    items_.pop_back();
    const std::size_t n = items_.size();
    if (n == 0) return;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = ARITY * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = first + ARITY < n ? first + ARITY : n;
      for (std::size_t c = first + 1; c < end; ++c)
        if (items_[best] < items_[c]) best = c;
      if (!(last < items_[best])) break;
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = last;
  }

 private:
  static constexpr std::size_t ARITY = 4;
  BigVector<T> items_;
};

}  // namespace crackmesh::volume::detail
