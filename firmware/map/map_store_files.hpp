// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/status.hpp"
#include "firmware/map/map_store.hpp"
#include "firmware/map/upload_map.hpp"
#include "platform/store/store_syscalls.hpp"

namespace fidpose::node {

/// Says whether a stored upload may be used: true when `upload` carries a valid signature under a key the
/// node holds (and makes a map it can hold). `user` is the pointer given with it.
using StoredUploadCheck = bool (*)(void* user, std::span<const std::uint8_t> upload);

/// What MapStore::load found.
struct MapStoreLoad {
  StoreGeneration in_use;  ///< the generation to start from (its upload empty: none yet, use map.initial)
  SequenceFloors floors;   ///< the highest floors of every readable generation header
  /// The other generation is damaged, unreadable, missing or refused by the check: the one in use may not
  /// be the newest (health_t.map_store_fallback). `note` says what was wrong.
  bool fell_back = false;
  std::string note;
};

/// The node's map store on disk: two generation files, `<store>.a` and `<store>.b` (map_store.hpp), each
/// replaced atomically (platform/store/atomic_file.hpp). An accepted upload is written in two steps, so
/// that at every moment both files carry its floor before either carries its map:
///   1. the file of the generation in use is rewritten with the same upload and the raised floors;
///   2. the other file gets the new generation (generation + 1, the new upload, the raised floors).
/// A damaged newest file therefore falls back to the previous map without lowering a floor, and a
/// vanished file is never mistaken for a fresh node: a store with neither file is "not provisioned" and
/// the node refuses to start (fidpose-node --provision writes one).
///
/// A failure after a rename (opening or fsyncing the directory) leaves the disk in doubt: the rename may
/// or may not survive a power loss. The upload is then refused (the ack never says "accepted" for a map
/// that may vanish), a step-2 file is removed again so that a restart uses the map in use, and every
/// later write is refused until the node restarts (`inDoubt`). Raised floors are kept either way.
///
/// One thread at a time (the map manager's upload thread).
class MapStore {
 public:
  /// Uses the files of `store_path` through `sys` (nullptr: the real file system).
  void init(const std::string& store_path, platform::StoreSyscalls* sys);

  /// Reads both generation files and picks the newest whose header reads and whose upload passes `check`
  /// (an empty upload needs no check). kNotFound when neither file exists, `error` saying whether the
  /// directory is missing or the store was never provisioned; kParseError when no generation is usable,
  /// `error` naming each file's problem. Remembers what it chose for write().
  Status load(StoredUploadCheck check, void* user, MapStoreLoad* out, std::string* error);

  /// Writes an empty store (two generations without an upload) whose floors are `floors` raised by the
  /// floors of every generation header still readable (a re-provisioning never lowers a floor it can
  /// read). Creates the store's directory (one level, mode 0700) when missing. Refuses (kInvalidArgument)
  /// when a generation file exists and `force` is false. `floors_out` (optional): what was written.
  Status provision(const SequenceFloors& floors, bool force, SequenceFloors* floors_out, std::string* error);

  /// Persists an accepted upload (signed bytes, its key id and sequence) after load(): accepted, or
  /// REASON_STORAGE_FAILED with the step and errno. The floors may be raised even when refused (step 1
  /// done): floors() says what holds.
  UploadVerdict write(std::span<const std::uint8_t> upload, std::int32_t key_id, std::int64_t seq);

  /// The floors the disk may hold (never lower than what a restart would read).
  [[nodiscard]] const SequenceFloors& floors() const { return in_use_.floors; }
  /// A write failed after a rename; writes are refused until restart.
  [[nodiscard]] bool inDoubt() const { return in_doubt_; }
  /// One line about the last write()'s failing file step, naming the whole path and the errno ("map store:
  /// creating '/var/lib/fidpose/map.store.b.tmp' failed: ENOENT (No such file or directory)"); empty when
  /// the last write() did not fail on a file.
  [[nodiscard]] const std::string& lastWriteError() const { return last_write_error_; }
  /// The file of generation slot 0 (".a") or 1 (".b").
  [[nodiscard]] std::string slotPath(int slot) const;

 private:
  std::string path_;
  platform::StoreSyscalls* sys_ = nullptr;
  bool loaded_ = false;
  bool in_doubt_ = false;
  int slot_in_use_ = 0;
  StoreGeneration in_use_;
  std::string text_;  ///< the generation file being written
  std::string last_write_error_;
};

}  // namespace fidpose::node
