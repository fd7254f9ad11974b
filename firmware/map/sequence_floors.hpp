// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace fidpose::node {

/// The replay floors of the map store: for each key id, the highest sender sequence the node has accepted
/// (or was provisioned with) under that key; an upload must carry a sequence above its key's floor.
/// One floor applies to every key id (`allKeys`, set by provisioning), and up to kMaxKeys key ids have a
/// floor of their own above it (uploads raise them). Fixed size; nothing allocates.
class SequenceFloors {
 public:
  /// Key ids with a floor of their own (the protocol rotates between a current and a next key).
  static constexpr std::size_t kMaxKeys = 8;

  /// The floor of `key_id`: the higher of allKeys() and its own.
  [[nodiscard]] std::int64_t floorOf(std::int32_t key_id) const;
  /// The floor every key id has at least.
  [[nodiscard]] std::int64_t allKeys() const { return all_keys_; }
  /// Raises the floor of every key id to at least `seq`.
  void raiseAll(std::int64_t seq);
  /// Raises the floor of `key_id` to at least `seq`. False, with nothing changed, when `key_id` would need
  /// an entry and all kMaxKeys are taken.
  [[nodiscard]] bool raise(std::int32_t key_id, std::int64_t seq);
  /// Each floor becomes the higher of its own and `other`'s. An entry of `other` that finds no room
  /// raises allKeys() instead (stricter, never looser).
  void merge(const SequenceFloors& other);

  /// Key ids with a floor of their own, ascending; their number and each one's id and floor.
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] std::int32_t keyId(std::size_t i) const { return key_ids_[i]; }
  [[nodiscard]] std::int64_t ownFloor(std::size_t i) const { return seqs_[i]; }

  bool operator==(const SequenceFloors& other) const;

 private:
  std::int64_t all_keys_ = 0;
  std::array<std::int32_t, kMaxKeys> key_ids_{};
  std::array<std::int64_t, kMaxKeys> seqs_{};
  std::size_t count_ = 0;
};

}  // namespace fidpose::node
