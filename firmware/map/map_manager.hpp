#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/status.hpp"
#include "fidpose/map_ack_t.hpp"
#include "map/marker_map.hpp"

namespace fidpose::node {

/// Where the map manager keeps its state.
struct MapManagerConfig {
  std::string initial_map_path;  ///< the map to use when the store holds none (YAML, map format)
  std::string store_path;        ///< the accepted map, persisted atomically (with its sender sequence)
  std::string key_path;          ///< pre-shared HMAC-SHA256 key file
  std::size_t max_markers = 1024;
  std::size_t max_upload_bytes = 1 << 20;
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
  /// must be init()ed with max_markers capacity) with the map to start with.
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  /// Verifies one upload (its encoded bytes) and fills the ack (version, accepted, reason).
  void handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  /// Frame path: when an accepted map waits, swaps it into `active` and sets `version`; true then.
  bool takePending(MarkerMap* active, std::int32_t* version);

 private:
  std::unique_ptr<MapManagerImpl> impl_;
};

}  // namespace fidpose::node
