#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "map/marker_map.hpp"

namespace fidpose::node {

/// The node's map store: the accepted map and the sender sequence of the upload that brought it, in one
/// file so that an atomic replacement (platform/store/atomic_file.hpp) changes both or neither. Text:
///
///   fidpose_map_store 1
///   sender_seq 1734567890123456
///   version 7
///   map_bytes 5120
///   map_sha256 9f86d081884c7d65...(64 hex digits)
///                                     <- one empty line
///   <map_bytes bytes: the map in the marker map format, src/map/marker_map_format.md>
///
/// The header's version repeats the map's `version` key; both must agree. The digest guards against a
/// damaged file (a disk error, an edit): a store that breaks any rule is refused, never used.
inline constexpr int kMapStoreFormatVersion = 1;

/// The text of a store holding `map` (its version is map.version()) accepted with `sender_seq`.
/// Allocates (off the frame path). Empty when the map cannot be written (never for a valid map).
std::string encodeMapStore(const MarkerMap& map, std::int64_t sender_seq);

/// Reads a store's text into `map` (through `scratch`, both init()ed with the same capacity; `map` is
/// unchanged on failure) and its sequence into `sender_seq`. kParseError with `error` naming the rule
/// broken ("map store: map_sha256 does not match the map text: the store is damaged") when it is not a
/// whole, consistent store; kCapacityExceeded when the map holds more markers than `map` has room for.
Status decodeMapStore(std::string_view text, MarkerMap* map, MarkerMap* scratch, std::int64_t* sender_seq,
                      std::string* error);

/// Reads the store file `path`: `found` false (and success) when there is no such file; otherwise as
/// decodeMapStore, with kIoError when the file cannot be read. `error` names the file.
Status readMapStore(const std::string& path, MarkerMap* map, MarkerMap* scratch, std::int64_t* sender_seq,
                    bool* found, std::string* error);

}  // namespace fidpose::node
