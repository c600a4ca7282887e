// Private: the hash of the live front faces, oriented id triple -> face record.
//
// Open addressing with linear probing and backward-shift deletion (no tombstones), 16
// bytes a slot, grown at half load: a lookup touches one or two cache lines, which the
// advancing front does for every face a new tet might close.
#pragma once

#include <cstdint>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume::detail {

// A face by its ids sorted, and its winding: c is complemented (~c < 0) when (a, b, c) was
// an odd permutation of the sorted order. A face and its reverse have different keys:
// at an interface between two solids both are on the front at once, one for each side.
struct FaceKey {
  geometry::Index a, b, c;
  bool operator==(const FaceKey&) const = default;
};

inline FaceKey key_of(geometry::Index a, geometry::Index b, geometry::Index c) {
  const geometry::SortedIds s = geometry::sort_ids(a, b, c);
  return {s.a, s.b, s.odd ? ~s.c : s.c};
}

class FaceTable {
 public:
  static constexpr geometry::Index NONE = geometry::NO_INDEX;

  explicit FaceTable(std::size_t expected = 1024) { rehash(capacity_for(expected)); }

  geometry::Index find(const FaceKey& k) const {
    for (std::size_t i = slot_of(k);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.value == NONE) return NONE;
      if (s.key == k) return s.value;
    }
  }

  void insert(const FaceKey& k, geometry::Index value) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    for (std::size_t i = slot_of(k);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.value == NONE) {
        s = {k, value};
        ++size_;
        return;
      }
      if (s.key == k) {
        s.value = value;
        return;
      }
    }
  }

  void erase(const FaceKey& k) {
    std::size_t i = slot_of(k);
    for (;; i = (i + 1) & mask_) {
      if (slots_[i].value == NONE) return;
      if (slots_[i].key == k) break;
    }
    slots_[i].value = NONE;
    --size_;
    // Shift back the entries of the probe run that follows, so no lookup stops early.
    for (std::size_t j = (i + 1) & mask_; slots_[j].value != NONE; j = (j + 1) & mask_) {
      const std::size_t home = slot_of(slots_[j].key);
      const bool stays = (i <= j) ? (i < home && home <= j) : (i < home || home <= j);
      if (stays) continue;
      slots_[i] = slots_[j];
      slots_[j].value = NONE;
      i = j;
    }
  }

 private:
  struct Slot {
    FaceKey key{0, 0, 0};
    geometry::Index value = NONE;
  };

  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 64;
    while (c < 2 * n) c *= 2;
    return c;
  }
  std::size_t slot_of(const FaceKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.a)) * 0x9E3779B97F4A7C15ull;
    h ^= (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.b)) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.c)) + 0x85EBCA77C2B2AE63ull) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 31)) & mask_;
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.value != NONE) insert(s.key, s.value);
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace crackmesh::volume::detail
