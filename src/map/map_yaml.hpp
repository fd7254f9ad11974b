// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "map/marker_map.hpp"

namespace fidpose {

/// The marker map file format this code reads and writes (the value of the `fidpose_map` key).
/// The format is described in map/marker_map_format.md.
inline constexpr int kMarkerMapFormatVersion = 1;

/// Why and where reading a marker map failed. Fixed size; filled without allocating.
struct MapParseError {
  StatusCode code = StatusCode::kOk;  ///< kParseError (syntax, schema) or kCapacityExceeded
  int line = 0;                       ///< 1-based line of the text at fault; 0 when not tied to a line
  int marker = -1;                    ///< 0-based index of the entry under `markers`; -1 outside them
  char field[24] = {};                ///< the key at fault ("side_m", "markers", ...); empty when none
  /// One line for people, e.g. "line 12: markers[2].side_m: must be a positive finite number (got -0.05)".
  char message[256] = {};

  [[nodiscard]] bool ok() const { return code == StatusCode::kOk; }
};

/// Reads a marker map from YAML text (format version kMarkerMapFormatVersion) and checks its schema.
///
/// The text is read into `scratch` (emptied first; its capacity bounds the number of markers); only when
/// every line has been read and checked are `map` and `scratch` swapped, so on failure `map` is untouched
/// and on success `scratch` holds the previous map. Allocates nothing when `scratch` has been initialised.
MapParseError parseMarkerMap(std::string_view text, MarkerMap* map, MarkerMap* scratch);

/// As above, with a scratch map of map->capacity() (MarkerMap::kDefaultCapacity if `map` has none)
/// allocated for the call. For host tools and init time.
MapParseError parseMarkerMap(std::string_view text, MarkerMap* map);

/// Writes `map` as YAML text in the format parseMarkerMap() reads; every number is written with the
/// shortest digits that read back to the same double, so reading the text gives an identical map.
/// Writes at most `capacity` bytes to `out` (NUL-terminated when the text fits, i.e. when the return
/// value is less than `capacity`) and returns the length of the whole text without the NUL, like
/// snprintf. Allocates nothing.
std::size_t writeMarkerMap(const MarkerMap& map, char* out, std::size_t capacity);

/// writeMarkerMap() into a string (allocates). For host tools and tests.
std::string formatMarkerMap(const MarkerMap& map);

}  // namespace fidpose
