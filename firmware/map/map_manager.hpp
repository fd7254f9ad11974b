#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "fidpose/map_ack_t.hpp"
#include "map/marker_map.hpp"
#include "platform/store/store_syscalls.hpp"

namespace fidpose::node {

/// Where the map manager keeps its state.
struct MapManagerConfig {
  std::string initial_map_path;    ///< the map to use when the store holds none (YAML, map format)
  std::string store_path;          ///< the map store: files <store>.a and <store>.b (map_store_files.hpp)
  /// map.store_provision: auto: a store with neither file (nor directory) is provisioned empty, floor 0,
  /// at init (a bench; a flying node is provisioned with fidpose-node --provision and refuses to start
  /// without its store).
  bool store_provision_auto = false;
  platform::StoreSyscalls* store_syscalls = nullptr;  ///< the store's file system calls (nullptr: real)
  std::string key_path;            ///< pre-shared HMAC-SHA256 key file (platform/crypto/key_file.hpp)
  std::int32_t key_id = 1;         ///< map_upload_t.key_id of that key; uploads naming another are refused
  std::size_t max_markers = 1024;  ///< map capacity, 1..map_upload_t::MAX_MARKERS
  std::size_t max_upload_bytes = 1 << 20;  ///< longest upload message decoded, bytes
};

class MapManagerImpl;

/// Receives map uploads, verifies them (size, decode, limits, finite values, unique ids, capacity,
/// HMAC-SHA256 signature, increasing sender sequence), persists an accepted map atomically and hands it to
/// the frame path, which swaps it in at a frame boundary.
///
/// Checks, in order, each with its map_ack_t reason: length over max_upload_bytes (TOO_LARGE) or under
/// an empty upload, wrong fingerprint (MALFORMED); key_id not config.key_id or HMAC mismatch over the
/// received bytes (BAD_SIGNATURE) -- nothing unauthenticated is decoded; decodeChecked (MALFORMED, or
/// TOO_LARGE for a count over MAX_MARKERS); version <= 0 (INVALID_VALUES); sender_seq not above the last
/// accepted (STALE_SEQUENCE); version not above the newest accepted (STALE_VERSION); more markers than
/// max_markers (TOO_LARGE); a marker's values (INVALID_VALUES); a repeated id (DUPLICATE_MARKER); the
/// store write (STORAGE_FAILED). A refusal changes nothing held. The ack echoes sender_seq and version
/// from the wire whenever the fixed fields are there, so a sender can match even a refusal.
///
/// Threads: handleUpload() runs on the LCM receive thread (off the frame path, may allocate);
/// takePending() runs on the frame path and never blocks or allocates.
class MapManager {
 public:
  MapManager();
  ~MapManager();

  /// Reads the key and the map store, sizes everything, and fills `active` (which must be init()ed with
  /// max_markers capacity) with the map to start with: the newest stored upload whose signature verifies
  /// again, else (a provisioned store without an upload) the initial map file's, else an empty map
  /// (version 0). The replay floors come from the store. A store that is missing (not provisioned, unless
  /// config.store_provision_auto) or has no usable generation fails init: it is never replaced by the
  /// initial map, which would let older uploads be replayed. A damaged newest generation falls back to the
  /// previous one (storeFellBack(), warning()). On failure lastError() says what and where.
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  /// Verifies one upload (its encoded bytes) and fills the ack (version, accepted, reason).
  void handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  /// Frame path: when an accepted map waits, swaps it into `active` and sets `version`; true then.
  bool takePending(MarkerMap* active, std::int32_t* version);

  /// One line about the last init() failure, naming the file and the problem; empty after success.
  [[nodiscard]] std::string_view lastError() const;
  /// Warnings from init() to log, one a line (a key file readable by group or others, a store fallback,
  /// an automatic provisioning); empty when none.
  [[nodiscard]] std::string_view warning() const;
  /// The store's newest generation could not be used at init (health_t.map_store_fallback).
  [[nodiscard]] bool storeFellBack() const;
  /// A store write failed after its rename: uploads are refused until restart (health_t.map_store_in_doubt).
  [[nodiscard]] bool storeInDoubt() const;

 private:
  std::unique_ptr<MapManagerImpl> impl_;
};

}  // namespace fidpose::node
