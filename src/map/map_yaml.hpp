// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/parse_error.hpp"
#include "map/marker_map.hpp"

namespace fidpose {

/// The marker map file format this code reads and writes (the value of the `fidpose_map` key).
/// The format is described in map/marker_map_format.md.
inline constexpr int kMarkerMapFormatVersion = 1;

/// Reads a marker map from YAML text (format version kMarkerMapFormatVersion) and checks its schema.
///
/// The text is parsed (text/yaml.hpp) and its markers are read into `scratch` (emptied first; its capacity
/// bounds the number of markers); only when the whole text has been read and checked are `map` and
/// `scratch` swapped, so on failure `map` is untouched and on success `scratch` holds the previous map.
/// Allocates the text's YAML tree (init time and host tools only); the maps' storage is swapped, not made.
///
/// The error names the key path at fault ("markers[2].side_m"), its line and column: kParseError for the
/// syntax and the schema, kCapacityExceeded for more markers than scratch->capacity() (or a text beyond
/// the reader's limits), kInvalidArgument for unusable maps.
ParseError parseMarkerMap(std::string_view text, MarkerMap* map, MarkerMap* scratch);

/// As above, with a scratch map of map->capacity() (MarkerMap::kDefaultCapacity if `map` has none)
/// allocated for the call. For host tools and init time.
ParseError parseMarkerMap(std::string_view text, MarkerMap* map);

/// Writes `map` as YAML text in the format parseMarkerMap() reads; every number is written with the
/// shortest digits that read back to the same double, so reading the text gives an identical map.
/// Writes at most `capacity` bytes to `out` (NUL-terminated when the text fits, i.e. when the return
/// value is less than `capacity`) and returns the length of the whole text without the NUL, like
/// snprintf. Allocates nothing.
std::size_t writeMarkerMap(const MarkerMap& map, char* out, std::size_t capacity);

/// writeMarkerMap() into a string (allocates). For host tools and tests.
std::string formatMarkerMap(const MarkerMap& map);

}  // namespace fidpose
