// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/sequence_floors.hpp"

#include <algorithm>

namespace fidpose::node {

std::int64_t SequenceFloors::floorOf(std::int32_t key_id) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (key_ids_[i] == key_id) return std::max(all_keys_, seqs_[i]);
  }
  return all_keys_;
}

void SequenceFloors::raiseAll(std::int64_t seq) {
  all_keys_ = std::max(all_keys_, seq);
  // Entries at or below the common floor say nothing more: they go, freeing room.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (seqs_[i] > all_keys_) {
      key_ids_[kept] = key_ids_[i];
      seqs_[kept] = seqs_[i];
      ++kept;
    }
  }
  count_ = kept;
}

bool SequenceFloors::raise(std::int32_t key_id, std::int64_t seq) {
  if (seq <= floorOf(key_id)) return true;
  std::size_t at = 0;
  while (at < count_ && key_ids_[at] < key_id) ++at;
  if (at < count_ && key_ids_[at] == key_id) {
    seqs_[at] = seq;
    return true;
  }
  if (count_ == kMaxKeys) return false;
  for (std::size_t i = count_; i > at; --i) {
    key_ids_[i] = key_ids_[i - 1];
    seqs_[i] = seqs_[i - 1];
  }
  key_ids_[at] = key_id;
  seqs_[at] = seq;
  ++count_;
  return true;
}

void SequenceFloors::merge(const SequenceFloors& other) {
  raiseAll(other.all_keys_);
  for (std::size_t i = 0; i < other.count_; ++i) {
    if (!raise(other.key_ids_[i], other.seqs_[i])) raiseAll(other.seqs_[i]);
  }
}

bool SequenceFloors::operator==(const SequenceFloors& other) const {
  if (all_keys_ != other.all_keys_ || count_ != other.count_) return false;
  for (std::size_t i = 0; i < count_; ++i) {
    if (key_ids_[i] != other.key_ids_[i] || seqs_[i] != other.seqs_[i]) return false;
  }
  return true;
}

}  // namespace fidpose::node
