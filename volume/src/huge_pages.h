// Private: an allocator for the mesher's large arrays that asks Linux for transparent huge
// pages (madvise) for blocks of 2 MB and more. The front, its tree and the octree are read
// at random; with 2 MB pages those reads miss the TLB less: the octree of the l corpus cases
// is built 23-43% faster (medians of 5 interleaved runs), the front the same or a little
// faster, at about 6% more peak memory. (From 2 MB rather than 4: generation of cube_void_l
// and bracket_l another 1.5-2% faster, peak memory of graded_l +0.3%.) Smaller blocks come
// from operator new as usual.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace crackmesh::volume::detail {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t PAGE = std::size_t{2} << 20;
  static constexpr std::size_t LARGE = PAGE;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < LARGE) return std::allocator<T>().allocate(n);  // (over-aligned types too)
    const std::size_t rounded = (bytes + PAGE - 1) / PAGE * PAGE;
    void* p = std::aligned_alloc(PAGE, rounded);
    if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without it, ordinary pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < LARGE)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

// Asks for transparent huge pages for the 2 MB pages that lie wholly inside the storage
// `v` has reserved, before it is written (a hint: a std::vector that leaves the mesher,
// whose allocator cannot be HugePageAllocator).
template <class T>
void advise_huge_pages(std::vector<T>& v) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t PAGE = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = begin + v.capacity() * sizeof(T);
  const std::uintptr_t first = (begin + PAGE - 1) / PAGE * PAGE, last = end / PAGE * PAGE;
  if (first < last) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

}  // namespace crackmesh::volume::detail
