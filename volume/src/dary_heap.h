// Private: a max-heap with four children a node, for the front's queue of faces. The
// front's heap holds a few hundred thousand entries, beyond the second-level cache: four
// children a level halve the levels (and the cache misses) of a pop against a binary heap,
// and the four children are adjacent in memory. Same interface and order as
// std::priority_queue (top() is the greatest by operator<).
#pragma once

#include <algorithm>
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
  void reserve(std::size_t n) { items_.reserve(n); }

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
      // Which child comes next depends on the children's loads, and the next level's
      // address on that choice: a chain of misses. The grandchildren (ARITY * ARITY entries
      // in a row) are fetched now, while the children are compared.
      if (const std::size_t g = ARITY * first + 1; g < n) {
        const char* p = reinterpret_cast<const char*>(&items_[g]);
        const std::size_t bytes = std::min(ARITY * ARITY, n - g) * sizeof(T);
        for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(p + b);
      }
      std::size_t best = first;
      if (first + ARITY <= n) {  // (a tournament: the two pairs are compared independently)
        const std::size_t a = items_[first] < items_[first + 1] ? first + 1 : first;
        const std::size_t b = items_[first + 2] < items_[first + 3] ? first + 3 : first + 2;
        best = items_[a] < items_[b] ? b : a;
      } else {
        for (std::size_t c = first + 1; c < n; ++c)
          if (items_[best] < items_[c]) best = c;
      }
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

// A DaryHeap behind a small sorted buffer of recent entries, in the same order: a new
// entry goes into the buffer, the least buffered entry moves into the heap when the buffer
// is full (or is dropped, when dead(entry) says it will never be wanted), and top() and
// pop() take the greater of the buffer's greatest and the heap's top. The front's new
// faces are mostly the next to be taken: on the corpus, half the entries leave from the
// buffer and never pass through the heap (whose pushes and pops each cost a few cache
// misses). 16 entries: 32 and 64 were no faster.
template <class T, std::size_t R>
class BufferedHeap {
 public:
  bool empty() const { return n_ == 0 && heap_.empty(); }
  const T& top() const { return from_buffer() ? buffer_[n_ - 1] : heap_.top(); }
  void reserve(std::size_t n) { heap_.reserve(n); }
  void pop() {
    if (from_buffer())
      --n_;
    else
      heap_.pop();
  }
  template <class Dead>
  void push(const T& value, Dead&& dead) {
    if (n_ == R) {
      if (!dead(buffer_[0])) heap_.push(buffer_[0]);
      for (std::size_t k = 1; k < R; ++k) buffer_[k - 1] = buffer_[k];
      --n_;
    }
    std::size_t j = n_++;
    for (; j > 0 && value < buffer_[j - 1]; --j) buffer_[j] = buffer_[j - 1];
    buffer_[j] = value;
  }

 private:
  bool from_buffer() const { return n_ > 0 && (heap_.empty() || heap_.top() < buffer_[n_ - 1]); }
  T buffer_[R];  // ascending: the greatest last
  std::size_t n_ = 0;
  DaryHeap<T> heap_;
};

}  // namespace crackmesh::volume::detail
