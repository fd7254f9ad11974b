// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/map_store_files.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

#include <fcntl.h>

#include "fidpose/map_ack_t.hpp"
#include "platform/store/atomic_file.hpp"

namespace fidpose::node {
namespace {

/// Largest generation file read: a largest upload (1024 markers, about 0.5 MB) with room to spare.
constexpr std::size_t kMaxStoreBytes = 16u << 20;

/// One generation file as read.
struct SlotRead {
  enum class State { kMissing, kUnreadable, kDamaged, kRefused, kOk };
  State state = State::kMissing;
  StoreGeneration generation;
  std::string problem;  ///< "'map.store.a': ..." when not kOk
};

std::string errnoText(int error_number) {
  const char* name = strerrorname_np(error_number);
  std::string text = name != nullptr ? std::string(name) : "errno " + std::to_string(error_number);
  text += " (";
  text += std::strerror(error_number);
  text += ")";
  return text;
}

SlotRead readSlot(platform::StoreSyscalls& sys, const std::string& path) {
  SlotRead slot;
  std::string bytes;
  const platform::FileReadResult read = platform::readFileBytes(sys, path, kMaxStoreBytes, &bytes);
  if (read.error_number == ENOENT) {
    slot.problem = "'" + path + "' is missing";
    return slot;
  }
  if (!read.ok()) {
    slot.state = SlotRead::State::kUnreadable;
    slot.problem = "'" + path + "' cannot be read: " + errnoText(read.error_number);
    return slot;
  }
  std::string error;
  if (!decodeStoreGeneration(bytes, &slot.generation, &error).ok()) {
    slot.state = SlotRead::State::kDamaged;
    slot.problem = "'" + path + "': " + error;
    return slot;
  }
  slot.state = SlotRead::State::kOk;
  return slot;
}

/// True when `path` holds a store of the single-file format before the two generations ("fidpose_map_store
/// 1", then "sender_seq N"); `sender_seq` receives its N.
bool singleFileStore(platform::StoreSyscalls& sys, const std::string& path, std::int64_t* sender_seq) {
  std::string bytes;
  if (!platform::readFileBytes(sys, path, kMaxStoreBytes, &bytes).ok()) return false;
  constexpr std::string_view kHead = "fidpose_map_store 1\nsender_seq ";
  if (bytes.compare(0, kHead.size(), kHead) != 0) return false;
  const char* first = bytes.data() + kHead.size();
  const char* last = bytes.data() + bytes.size();
  const auto [ptr, ec] = std::from_chars(first, last, *sender_seq);
  return ec == std::errc() && ptr != last && *ptr == '\n' && *sender_seq >= 0;
}

/// 'path' (GCC 12 misreads "'" + std::string as an overlapping copy).
std::string quoted(const std::string& path) {
  std::string text;
  text.reserve(path.size() + 2);
  text.push_back('\'');
  text += path;
  text.push_back('\'');
  return text;
}

bool afterRename(const platform::FileWriteResult& r) {
  return r.failed_step == platform::FileStep::kOpenDir || r.failed_step == platform::FileStep::kSyncDir;
}

std::span<const std::uint8_t> bytesOf(const std::string& text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

/// The file a failed write step was on: the temporary file before the rename, the destination after.
std::string failedFile(const platform::FileWriteResult& r, const std::string& path) {
  const bool on_temp =
      r.failed_step == platform::FileStep::kOpenTemp || r.failed_step == platform::FileStep::kWrite ||
      r.failed_step == platform::FileStep::kSyncTemp || r.failed_step == platform::FileStep::kCloseTemp;
  return on_temp ? platform::temporaryPathFor(path) : path;
}

/// The refusal of a failed store write: the step, the generation, the errno and the file's name (the ack's
/// text holds 63 characters: the whole path is in MapStore::lastWriteError()).
UploadVerdict storageFailed(const char* what, unsigned long long generation,
                            const platform::FileWriteResult& r, const std::string& path) {
  const char* name = strerrorname_np(r.error_number);
  const std::size_t slash = path.find_last_of('/');
  const char* file = path.c_str() + (slash == std::string::npos ? 0 : slash + 1);
  return UploadVerdict::refuse(map_ack_t::REASON_STORAGE_FAILED, "store: %s gen %llu%s failed: %s ('%s')",
                               platform::fileStepName(r.failed_step), generation, what, name ? name : "?",
                               file);
}

}  // namespace

void MapStore::init(const std::string& store_path, platform::StoreSyscalls* sys) {
  path_ = store_path;
  sys_ = sys != nullptr ? sys : &platform::realStoreSyscalls();
  loaded_ = false;
  in_doubt_ = false;
  slot_in_use_ = 0;
  in_use_ = StoreGeneration{};
}

std::string MapStore::slotPath(int slot) const { return path_ + (slot == 0 ? ".a" : ".b"); }

Status MapStore::load(StoredUploadCheck check, void* user, MapStoreLoad* out, std::string* error) {
  loaded_ = false;
  SlotRead slots[2] = {readSlot(*sys_, slotPath(0)), readSlot(*sys_, slotPath(1))};
  if (slots[0].state == SlotRead::State::kMissing && slots[1].state == SlotRead::State::kMissing) {
    const std::string dir = platform::directoryOf(path_);
    const int fd = sys_->open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
    if (fd >= 0) sys_->close(fd);
    if (fd < 0) {
      *error = "map store '" + path_ + "': its directory '" + dir + "' cannot be opened: " + errnoText(-fd) +
               " (a lost store is not a fresh one: provision it again with fidpose-node --provision)";
    } else if (std::int64_t old_seq = 0; singleFileStore(*sys_, path_, &old_seq)) {
      *error =
          "map store '" + path_ + "' is in the old single-file format (sender_seq " +
          std::to_string(old_seq) +
          "), which is not carried over (its map is not signed): provision the new store with fidpose-node "
          "--provision --config FILE --seq-floor " +
          std::to_string(old_seq) + " (or now), upload the map again, then remove the old file";
    } else {
      *error = "map store '" + path_ + "' is not provisioned (neither " + slotPath(0) + " nor " +
               slotPath(1) + " exists): run fidpose-node --provision --config FILE (firmware/README.md)";
    }
    return Status::failure(StatusCode::kNotFound, "map store not provisioned");
  }
  SequenceFloors floors;
  for (const SlotRead& s : slots) {
    if (s.state == SlotRead::State::kOk) floors.merge(s.generation.floors);
  }
  int order[2] = {0, 1};
  if (slots[1].state == SlotRead::State::kOk &&
      (slots[0].state != SlotRead::State::kOk ||
       slots[1].generation.generation > slots[0].generation.generation)) {
    std::swap(order[0], order[1]);
  }
  int chosen = -1;
  for (const int i : order) {
    SlotRead& s = slots[i];
    if (s.state != SlotRead::State::kOk) continue;
    const std::string& upload = s.generation.upload;
    if (upload.empty() || check(user, bytesOf(upload))) {
      chosen = i;
      break;
    }
    s.state = SlotRead::State::kRefused;
    s.problem = quoted(slotPath(i));
    s.problem += ": generation " + std::to_string(s.generation.generation) +
                 ": its upload does not verify under the node's keys";
  }
  if (chosen < 0) {
    *error =
        "map store '" + path_ + "' has no usable generation: " + slots[0].problem + "; " + slots[1].problem;
    return Status::failure(StatusCode::kParseError, "map store has no usable generation");
  }
  const SlotRead& other = slots[1 - chosen];
  out->fell_back = !(other.state == SlotRead::State::kOk &&
                     other.generation.generation < slots[chosen].generation.generation);
  out->note = out->fell_back ? other.problem : std::string();
  in_use_ = std::move(slots[chosen].generation);
  in_use_.floors = floors;
  slot_in_use_ = chosen;
  in_doubt_ = false;
  loaded_ = true;
  out->in_use = in_use_;
  out->floors = floors;
  return Status::success();
}

Status MapStore::provision(const SequenceFloors& floors, bool force, SequenceFloors* floors_out,
                           std::string* error) {
  const SlotRead slots[2] = {readSlot(*sys_, slotPath(0)), readSlot(*sys_, slotPath(1))};
  SequenceFloors merged = floors;
  std::uint64_t newest = 0;
  for (int i = 0; i < 2; ++i) {
    const SlotRead& s = slots[i];
    if (s.state != SlotRead::State::kMissing && !force) {
      *error = "map store '" + path_ + "' is already provisioned (" + slotPath(i) +
               " exists); --force replaces it, keeping the highest floors it can read";
      return Status::failure(StatusCode::kInvalidArgument, "map store already provisioned");
    }
    if (s.state == SlotRead::State::kOk) {
      merged.merge(s.generation.floors);
      newest = std::max(newest, s.generation.generation);
    }
  }
  const std::string dir = platform::directoryOf(path_);
  const int made = sys_->mkdir(dir.c_str(), 0700);
  if (made != 0 && made != -EEXIST) {
    *error = "map store: cannot create the directory '" + dir + "': " + errnoText(-made);
    return Status::failure(StatusCode::kIoError, "map store directory cannot be created");
  }
  // .b first, then .a: a provisioning cut short leaves at most one new (empty) generation, never a mix.
  for (int slot = 1; slot >= 0; --slot) {
    StoreGeneration g;
    g.generation = newest + static_cast<std::uint64_t>(2 - slot);
    g.floors = merged;
    text_ = encodeStoreGeneration(g);
    const platform::FileWriteResult r =
        platform::replaceFileAtomically(*sys_, slotPath(slot), bytesOf(text_));
    if (!r.ok()) {
      *error = "map store: " + r.describe(slotPath(slot));
      return Status::failure(StatusCode::kIoError, "map store cannot be written");
    }
  }
  if (floors_out != nullptr) *floors_out = merged;
  loaded_ = false;
  return Status::success();
}

UploadVerdict MapStore::write(std::span<const std::uint8_t> upload, std::int32_t key_id, std::int64_t seq) {
  last_write_error_.clear();
  if (!loaded_) return UploadVerdict::refuse(map_ack_t::REASON_STORAGE_FAILED, "store: not loaded");
  if (in_doubt_) {
    return UploadVerdict::refuse(map_ack_t::REASON_STORAGE_FAILED,
                                 "store in doubt after a failed directory fsync: restart the node");
  }
  SequenceFloors raised = in_use_.floors;
  if (!raised.raise(key_id, seq)) {
    return UploadVerdict::refuse(map_ack_t::REASON_STORAGE_FAILED, "store: no room for key id %d's floor",
                                 static_cast<int>(key_id));
  }
  // Step 1: the generation in use carries the new floor before any file carries the new map.
  StoreGeneration same = in_use_;
  same.floors = raised;
  text_ = encodeStoreGeneration(same);
  platform::FileWriteResult r =
      platform::replaceFileAtomically(*sys_, slotPath(slot_in_use_), bytesOf(text_));
  if (!r.ok()) {
    if (afterRename(r)) {
      // Same map either way; the raised floor may be on the disk, so it holds here too.
      in_use_.floors = raised;
      in_doubt_ = true;
    }
    last_write_error_ = "map store: " + r.describe(slotPath(slot_in_use_));
    return storageFailed(" (floor)", static_cast<unsigned long long>(same.generation), r,
                         failedFile(r, slotPath(slot_in_use_)));
  }
  in_use_.floors = raised;

  // Step 2: the new generation in the other file.
  const int other = 1 - slot_in_use_;
  StoreGeneration next;
  next.generation = in_use_.generation + 1;
  next.floors = raised;
  next.upload_key_id = key_id;
  next.upload_seq = seq;
  next.upload.assign(reinterpret_cast<const char*>(upload.data()), upload.size());
  text_ = encodeStoreGeneration(next);
  r = platform::replaceFileAtomically(*sys_, slotPath(other), bytesOf(text_));
  if (!r.ok()) {
    if (afterRename(r)) {
      // The new file may or may not survive a power loss; the upload is refused, so the file goes again:
      // a restart then finds the generation in use. Best effort: the disk is failing.
      in_doubt_ = true;
      platform::removeFileDurably(*sys_, slotPath(other));
    }
    last_write_error_ = "map store: " + r.describe(slotPath(other));
    return storageFailed("", static_cast<unsigned long long>(next.generation), r,
                         failedFile(r, slotPath(other)));
  }
  in_use_ = std::move(next);
  slot_in_use_ = other;
  return UploadVerdict{};
}

}  // namespace fidpose::node
