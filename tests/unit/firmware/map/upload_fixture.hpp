// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"
#include "firmware/map/map_manager.hpp"
#include "map/marker_map.hpp"
#include "platform/crypto/key_file.hpp"

namespace fidpose::test {

/// A fresh directory under /tmp for one test (`tag` and the process id in its name), emptied of what an
/// earlier run left.
std::string makeTempDir(const std::string& tag);

/// The 32-byte key whose every byte is `fill`.
void makeKey(std::uint8_t fill, platform::HmacKey* key);

/// Writes the key of makeKey(fill) as a key file `dir`/`name` (mode 0600); returns its path.
std::string writeKeyFile(const std::string& dir, const std::string& name, std::uint8_t fill);

/// An upload of `markers` dictionary markers, ids 0..markers-1, each with a covariance. Variant 0 uses
/// DICT_6X6_1000, variant 1 DICT_APRILTAG_36h11 (at most 587 markers) with other poses and sides, so the two
/// maps differ in every marker.
map_upload_t makeUpload(int markers, int variant, std::int64_t sender_seq, std::int32_t version,
                        std::int32_t key_id = 1, std::int32_t node_id = 1);

/// True when `ack` is signed with `key` as key `key_id` (map_ack_t.lcm): encoded and verified.
bool ackSignedWith(const map_ack_t& ack, const platform::HmacKey& key, std::int32_t key_id);

/// True when `ack` carries no signature (key_id 0, an all-zero signature).
bool ackUnsigned(const map_ack_t& ack);

/// True when ack.upload_sha256 is the SHA-256 of `bytes`.
bool ackDigestOf(const map_ack_t& ack, const std::vector<std::uint8_t>& bytes);

/// The encoding of `upload` signed with `key`.
std::vector<std::uint8_t> signUpload(const map_upload_t& upload, const platform::HmacKey& key);

/// An unsigned "accepted" ack carrying everything a forger on the group can copy from the encoded upload
/// `upload`: its sequence, version and node id, and its SHA-256. False when `upload` has no readable header.
bool forgedAcceptedAck(std::span<const std::uint8_t> upload, map_ack_t* ack);

/// The encoding of `upload` without a valid signature (all zeros).
std::vector<std::uint8_t> encodeUnsigned(const map_upload_t& upload);

/// Reads the whole file (empty when missing).
std::string readFile(const std::string& path);

/// What a node with the key makeKey(0x42) finds in the store `store_path` (node::MapStore::load).
struct StoredState {
  bool found = false;            ///< a usable store (false: not provisioned or no usable generation)
  std::uint64_t generation = 0;  ///< of the generation in use
  std::int64_t upload_seq = 0;   ///< its upload's sender_seq (0: no upload)
  std::int64_t floor = 0;        ///< the replay floor of key id 1
  bool fell_back = false;
  MarkerMap map;  ///< the map of its upload (capacity 1024; empty when none)
};

/// Loads the store as a node would (every generation's signature checked with makeKey(0x42)).
StoredState loadStoredState(const std::string& store_path);

/// A map manager as a node holds it: store `dir`/map.store (provisioned at init: map.store_provision
/// auto), key file `dir`/key.hex (makeKey(0x42)), key id 1, node id 1, 1000 acks per second (the rate
/// limit out of the way), its active map and version.
struct TestNode {
  explicit TestNode(const std::string& dir, std::size_t max_markers = 64);
  /// MapManager::init on the config.
  Status init();
  /// handleUpload of `bytes`; the ack (REQUIREs one: not dropped by the rate limit).
  map_ack_t upload(const std::vector<std::uint8_t>& bytes);

  node::MapManagerConfig config;
  MarkerMap active;
  std::int32_t version = -1;
  node::MapManager manager;
};

}  // namespace fidpose::test
