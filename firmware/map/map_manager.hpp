// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "fidpose/map_ack_t.hpp"
#include "map/marker_map.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/store/store_syscalls.hpp"

namespace fidpose::node {

/// The node id a node has out of the box (map.node_id), and the default of `fidpose map upload --node`.
inline constexpr std::int32_t kDefaultNodeId = platform::kDefaultMapNodeId;

/// Where the map manager keeps its state, its keys and its limits.
struct MapManagerConfig {
  std::string initial_map_path;  ///< the map to use when the store holds none (YAML, map format)
  std::string store_path;        ///< the map store: files <store>.a and <store>.b (map_store_files.hpp)
  /// map.store_provision: auto: a store with neither file (nor directory) is provisioned empty, floor 0,
  /// at init (a bench; a flying node is provisioned with fidpose-node --provision and refuses to start
  /// without its store).
  bool store_provision_auto = false;
  platform::StoreSyscalls* store_syscalls = nullptr;  ///< the store's file system calls (nullptr: real)
  /// Upload key file (platform/crypto/key_file.hpp; a path or credential:NAME); "" = no key is read and
  /// every upload is refused (and counted).
  std::string key_path;
  std::int32_t key_id = 1;                ///< map_upload_t.key_id of that key, > 0
  std::string next_key_path;              ///< a second key (key rotation), "" = none
  std::int32_t next_key_id = 2;           ///< its key id, > 0 and not key_id
  std::int32_t node_id = kDefaultNodeId;  ///< this node's id: uploads for another node are refused
  std::size_t max_markers = 1024;         ///< map capacity, 1..map_upload_t::MAX_MARKERS
  int max_acks_per_s = 10;  ///< refusals answered per second (token bucket of that many), 1..1000
};

/// The longest upload a node with map capacity `max_markers` decodes: the encoding of that many markers.
std::size_t maxUploadBytes(std::size_t max_markers);

class MapManagerImpl;

/// Receives map uploads (protocol v2, map_upload_t.lcm), verifies them (size, counts, HMAC-SHA256
/// signature under one of up to two keys, target node id, decode, increasing sender sequence per key,
/// limits, finite values, unique ids), persists an accepted map atomically, hands it to the frame path,
/// which swaps it in at a frame boundary, and signs its ack.
///
/// Every upload is verified. A token bucket of max_acks_per_s tokens (refilled at that rate) takes one
/// token per answer: a refusal without a token is counted (refused, and in uploadsDropped()) but not
/// answered; an accepted upload is always answered. So a flood of junk neither draws an ack per message
/// nor keeps a valid upload from being checked and acked. Checks, in order, each with its map_ack_t reason:
/// length over maxUploadBytes(max_markers) (TOO_LARGE) or under an empty upload, wrong fingerprint,
/// num_markers disagreeing with the length (MALFORMED) -- all before the HMAC; key_id not held or HMAC
/// mismatch (BAD_SIGNATURE, one text for both); node_id not config.node_id (WRONG_NODE) -- nothing
/// unauthenticated is decoded; decodeChecked (MALFORMED); version <= 0 (INVALID_VALUES); sender_seq not above
/// the last accepted for that key (STALE_SEQUENCE); version not above the newest accepted (STALE_VERSION); a
/// marker's values (INVALID_VALUES); a repeated id (DUPLICATE_MARKER); the store write (STORAGE_FAILED). A
/// refusal changes nothing held. The ack echoes sender_seq and version from the wire whenever the fixed
/// fields are there, carries the node id and the upload's SHA-256, and is signed with the upload's key when
/// its signature verified (unsigned, key_id 0, otherwise: map_ack_t.lcm).
///
/// Threads: handleUpload() runs on the LCM receive thread (off the frame path, may allocate);
/// takePending() runs on the frame path and never blocks or allocates.
class MapManager {
 public:
  MapManager();
  ~MapManager();

  /// Reads the keys (none when config.key_path and next_key_path are "") and the map store, sizes everything,
  /// and fills `active` (which must be init()ed with max_markers capacity) with the map to start with: the
  /// newest stored upload whose signature verifies again, else (a provisioned store without an upload) the
  /// initial map file's, else an empty map (version 0). The replay floors come from the store. A store that
  /// is missing (not provisioned, unless config.store_provision_auto) or has no usable generation fails init:
  /// it is never replaced by the initial map, which would let older uploads be replayed. A damaged newest
  /// generation falls back to the previous one (storeFellBack(), warning()). On failure lastError() says what
  /// and where.
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  /// Verifies one upload (its encoded bytes) and fills the ack, signed when the upload's signature
  /// verified. False when a refusal is over the ack rate: no ack to send then.
  bool handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  /// As handleUpload, with the time (monotonic nanoseconds) the rate limit counts from.
  bool handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack, std::int64_t now_ns);
  /// Frame path: when an accepted map waits, swaps it into `active` and sets `version`; true then.
  bool takePending(MarkerMap* active, std::int32_t* version);

  /// One line about the last init() failure, naming the file and the problem; empty after success.
  [[nodiscard]] std::string_view lastError() const;
  /// Warnings from init() to log, one a line (a key file readable by group or others, a store fallback,
  /// an automatic provisioning); empty when none.
  [[nodiscard]] std::string_view warning() const;
  /// After a handleUpload() refused for the store (REASON_STORAGE_FAILED): one line naming the file step's
  /// whole path and errno (the ack's text has room for the file's name only); empty otherwise. Same thread
  /// as handleUpload().
  [[nodiscard]] std::string_view lastStoreError() const;
  /// The store's newest generation could not be used at init (health_t.map_store_fallback).
  [[nodiscard]] bool storeFellBack() const;
  /// A store write failed after its rename: uploads are refused until restart (health_t.map_store_in_doubt).
  [[nodiscard]] bool storeInDoubt() const;
  /// Refusals left unanswered by the ack rate limit since init.
  [[nodiscard]] std::uint64_t uploadsDropped() const;
  /// Keys held (0..2).
  [[nodiscard]] int keysLoaded() const;

 private:
  std::unique_ptr<MapManagerImpl> impl_;
};

}  // namespace fidpose::node
