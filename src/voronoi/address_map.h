// src/voronoi/address_map.h — a small map from addresses to 32-bit values (internal).
//
// Per-thread scratch of the walks over a vertex's Delaunay star (src/voronoi/delaunay_neighbors.cpp),
// which fill and empty it once per vertex: open addressing, cleared in O(1) by bumping a stamp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace vcm::detail {

class AddressMap {
 public:
  void clear() {
    size_ = 0;
    if (++stamp_ == 0) {  // wrapped around: forget every slot for real
      std::fill(slots_.begin(), slots_.end(), Slot{});
      stamp_ = 1;
    }
  }

  /// Maps key to value unless it is there already. Returns the key's value and whether it is new.
  std::pair<std::uint32_t, bool> insert(const void* key, std::uint32_t value = 0) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    const auto [slot, inserted] = place(key, value);
    size_ += inserted;
    return {slot->value, inserted};
  }

 private:
  struct Slot {
    const void* key = nullptr;
    std::uint32_t value = 0;
    std::uint32_t stamp = 0;
  };

  // Fibonacci hashing: the top bits of the product mix every bit of the address.
  [[nodiscard]] std::size_t home(const void* key) const {
    return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(key) * 0x9E3779B97F4A7C15ull >> shift_);
  }

  std::pair<Slot*, bool> place(const void* key, std::uint32_t value) {
    for (std::size_t index = home(key);; index = (index + 1) & (slots_.size() - 1)) {
      Slot& slot = slots_[index];
      if (slot.stamp != stamp_) {
        slot = {key, value, stamp_};
        return {&slot, true};
      }
      if (slot.key == key) return {&slot, false};
    }
  }

  void grow() {
    std::vector<Slot> kept;
    for (const Slot& slot : slots_)
      if (slot.stamp == stamp_) kept.push_back(slot);
    slots_.assign(2 * slots_.size(), Slot{});
    --shift_;
    stamp_ = 1;
    for (const Slot& slot : kept) place(slot.key, slot.value);
  }

  std::vector<Slot> slots_ = std::vector<Slot>(128);
  int shift_ = 64 - 7;  // 2^7 = 128 slots
  std::size_t size_ = 0;
  std::uint32_t stamp_ = 1;
};

}  // namespace vcm::detail
