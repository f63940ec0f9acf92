#pragma once
// Open-addressing map from 64-bit keys to 32-bit values, sized once. Much faster than
// std::unordered_map for the millions of lookups that welding and edge matching make.
#include <cstdint>
#include <vector>

namespace clutter::detail {

class KeyTable {
 public:
  static constexpr std::uint32_t kMissing = 0xFFFFFFFFu;

  explicit KeyTable(std::size_t expected) {
    std::size_t size = 16;
    while (size < expected * 2) size <<= 1;
    mask_ = size - 1;
    keys_.resize(size);
    values_.assign(size, kMissing);
  }

  // Returns the value stored for key, inserting `value` first when the key is new.
  std::uint32_t findOrInsert(std::uint64_t key, std::uint32_t value) {
    for (std::size_t slot = mix(key) & mask_;; slot = (slot + 1) & mask_) {
      if (values_[slot] == kMissing) {
        keys_[slot] = key;
        values_[slot] = value;
        return value;
      }
      if (keys_[slot] == key) return values_[slot];
    }
  }

  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t slot = mix(key) & mask_;; slot = (slot + 1) & mask_) {
      if (values_[slot] == kMissing) return kMissing;
      if (keys_[slot] == key) return values_[slot];
    }
  }

  // Overwrites the value of an existing key, or inserts it.
  void set(std::uint64_t key, std::uint32_t value) {
    for (std::size_t slot = mix(key) & mask_;; slot = (slot + 1) & mask_) {
      if (values_[slot] == kMissing || keys_[slot] == key) {
        keys_[slot] = key;
        values_[slot] = value;
        return;
      }
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t mask_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
};

}  // namespace clutter::detail
