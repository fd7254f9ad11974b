#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "fidpose/map_ack_t.hpp"
#include "map/marker_map.hpp"

namespace fidpose::node {

/// Where the map manager keeps its state.
struct MapManagerConfig {
  std::string initial_map_path;    ///< the map to use when the store holds none (YAML, map format)
  std::string store_path;          ///< the accepted map, persisted atomically (with its sender sequence)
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
/// Threads: handleUpload() runs on the LCM receive thread (off the frame path, may allocate);
/// takePending() runs on the frame path and never blocks or allocates.
class MapManager {
 public:
  MapManager();
  ~MapManager();

  /// Reads the key and the stored map (or the initial one), sizes everything, and fills `active` (which
  /// must be init()ed with max_markers capacity) with the map to start with: the store's when the store
  /// file exists, else the initial map file's, else an empty map (version 0). A store that cannot be
  /// read or is damaged fails init (it is never used, nor silently replaced by the initial map, which
  /// would let older uploads be replayed). On failure lastError() says what and where.
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  /// Verifies one upload (its encoded bytes) and fills the ack (version, accepted, reason).
  void handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  /// Frame path: when an accepted map waits, swaps it into `active` and sets `version`; true then.
  bool takePending(MarkerMap* active, std::int32_t* version);

  /// One line about the last init() failure, naming the file and the problem; empty after success.
  [[nodiscard]] std::string_view lastError() const;
  /// A warning from init() to log (a key file readable by group or others); empty when none.
  [[nodiscard]] std::string_view warning() const;

 private:
  std::unique_ptr<MapManagerImpl> impl_;
};

}  // namespace fidpose::node
