#pragma once
/// @file flat_map.hpp
/// The hash map of the certificates' memories (the block triples the
/// optimal search decided, the sub-boxes the arc certificate bounded):
/// open addressing with linear probing, at most half full, no erase. It
/// spends a fraction of std::unordered_map's time in lookups, which the
/// searches make for every box they ask about. Values move when the table
/// grows: a pointer from Find or TryEmplace lasts until the next insertion
/// (or Clear).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace trigrasp {

/// Hash of a fixed-size array of unsigned words (the keys of the memories).
struct WordArrayHash {
  template <class Word, std::size_t N>
  std::size_t operator()(const std::array<Word, N>& key) const {
    // Every bit of every word reaches the low bits that pick the slot: a
    // multiply alone carries a bit only upwards, so keys differing in their
    // high bits alone (a node's level) would share a home and chain.
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (Word x : key) {
      h = (h ^ static_cast<std::uint64_t>(x)) * 0xff51afd7ed558ccdULL;
      h ^= h >> 32;
    }
    h *= 0xc4ceb9fe1a85ec53ULL;
    return static_cast<std::size_t>(h ^ (h >> 33));
  }
  std::size_t operator()(std::uint64_t key) const { return (*this)(std::array<std::uint64_t, 1>{key}); }
};

template <class Key, class Value, class Hash = WordArrayHash>
class FlatMap {
 public:
  /// Starts with 2^@p log2_slots slots (at least 2).
  explicit FlatMap(int log2_slots = 10) : slots_(std::size_t{1} << (log2_slots < 1 ? 1 : log2_slots)) {}

  /// The value of @p key, or nullptr when absent.
  const Value* Find(const Key& key) const {
    for (std::size_t i = Home(key);; i = (i + 1) & (slots_.size() - 1)) {
      const Slot& s = slots_[i];
      if (!s.used) return nullptr;
      if (Same(s.key, key)) return &s.value;
    }
  }
  Value* Find(const Key& key) { return const_cast<Value*>(std::as_const(*this).Find(key)); }

  /// The value of @p key, inserted value-initialised when absent; second:
  /// whether it was inserted.
  std::pair<Value*, bool> TryEmplace(const Key& key) {
    if (Value* v = Find(key)) return {v, false};
    if (2 * (used_ + 1) > slots_.size()) Grow();
    ++used_;
    return {&Place(Slot{key, Value{}, true}), true};
  }

  std::size_t size() const { return used_; }

  /// Empties the map and keeps its slots, so that a map filled again to the
  /// same size does not grow (nor take new memory) again.
  void Clear() {
    std::fill(slots_.begin(), slots_.end(), Slot{});
    used_ = 0;
  }

 private:
  struct Slot {
    Key key{};
    Value value{};
    bool used = false;
  };
  std::size_t Home(const Key& key) const { return Hash{}(key) & (slots_.size() - 1); }
  // Word by word: std::array's == calls memcmp, a tenth of a lookup.
  template <class K>
  static bool Same(const K& a, const K& b) {
    return a == b;
  }
  template <class Word, std::size_t N>
  static bool Same(const std::array<Word, N>& a, const std::array<Word, N>& b) {
    for (std::size_t i = 0; i < N; ++i) {
      if (a[i] != b[i]) return false;
    }
    return true;
  }
  Value& Place(Slot&& slot) {
    std::size_t i = Home(slot.key);
    while (slots_[i].used) i = (i + 1) & (slots_.size() - 1);
    slots_[i] = std::move(slot);
    return slots_[i].value;
  }
  void Grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (Slot& s : old) {
      if (s.used) Place(std::move(s));
    }
  }
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

}  // namespace trigrasp
