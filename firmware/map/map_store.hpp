// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "firmware/map/sequence_floors.hpp"

namespace fidpose::node {

/// One generation of the node's map store (map_store_files.hpp keeps two of them, in two files): the
/// signed upload that brought the map, exactly as received, and the replay floors at the time it was
/// written. Text header, then the upload's bytes:
///
///   fidpose_map_store 2
///   generation 12                        <- grows by one with every accepted upload; the newest is used
///   floor_all 1734000000000000           <- the floor of every key id (provisioning sets it)
///   floor 1 1734567890123456             <- key ids with a higher floor of their own, ascending, 0..8 lines
///   floor 2 1734567890000000
///   upload 1 1734567890123456 5120       <- its key id, sender_seq and length ("upload 0 0 0": none yet)
///   upload_sha256 9f86d081884c7d65...    <- SHA-256 of the upload bytes (64 hex digits)
///   header_sha256 0c1f9a...              <- SHA-256 of every byte above this line
///                                        <- one empty line
///   <the upload's bytes: an encoded, signed map_upload_t>
///
/// The header digest lets the floors of a generation be read even when its upload is damaged; the upload
/// digest tells a damaged upload from one that no longer verifies. The upload's own signature is checked
/// again when the store is loaded (MapStore::load): a store file cannot bring in a map the key did not
/// sign. No upload (a freshly provisioned store): the node uses map.initial.
inline constexpr int kMapStoreFormatVersion = 2;

/// The contents of one generation.
struct StoreGeneration {
  std::uint64_t generation = 0;    ///< 1.. ; the higher of two valid generations is the newer
  SequenceFloors floors;           ///< replay floors, including this upload's own sequence
  std::int32_t upload_key_id = 0;  ///< map_upload_t.key_id of the upload (0 when none)
  std::int64_t upload_seq = 0;     ///< map_upload_t.sender_seq of the upload (0 when none)
  std::string upload;              ///< the signed upload bytes as received; empty when none

  bool operator==(const StoreGeneration&) const = default;
};

/// The bytes of a generation file. Allocates (off the frame path).
std::string encodeStoreGeneration(const StoreGeneration& generation);

/// Reads a generation file's bytes into `out` (unchanged on failure). kParseError with `error` naming the
/// rule broken ("map store: header_sha256 does not match the header: the store is damaged"); kUnavailable
/// when libcrypto fails. Checks the header digest, every field, the upload's length and digest, not its
/// signature (MapStore::load does that through the map manager's check).
Status decodeStoreGeneration(std::string_view bytes, StoreGeneration* out, std::string* error);

}  // namespace fidpose::node
