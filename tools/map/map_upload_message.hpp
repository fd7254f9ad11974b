// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"
#include "map/marker_map.hpp"
#include "platform/crypto/key_file.hpp"

namespace fidpose::tools {

/// The fields of a map upload that do not come from the map itself.
struct MapUploadFields {
  std::int32_t version = 0;     ///< map version sent, > 0
  std::int64_t sender_seq = 0;  ///< > 0, greater than any earlier upload's to the node
  std::int32_t key_id = 1;      ///< which shared key signs it
  std::int32_t node_id = 1;     ///< the node it is for (the node's map.node_id)
  std::int64_t utime = 0;       ///< time of signing, microseconds since the Unix epoch
};

/// The map_upload_t carrying every marker of `map` with `fields`. Quaternions are sent with w >= 0 (the
/// sign flipped when needed: the same rotation), markers without covariance with an all-zero one.
/// Throws ToolError when the map has more than map_upload_t::MAX_MARKERS markers, the version is not
/// positive or the sequence is not positive.
map_upload_t buildMapUpload(const MarkerMap& map, const MapUploadFields& fields);

/// The LCM encoding of `upload` with its signature (HMAC-SHA256 under `key`, map_upload_t.lcm) in the last
/// 32 bytes: the bytes to publish. Throws ToolError when it cannot be encoded or signed.
std::vector<std::uint8_t> encodeSignedMapUpload(const map_upload_t& upload, const platform::HmacKey& key);

/// Why an ack does not answer an upload (empty when it does): the ack must decode, be signed (key_id
/// `key_id`, signature under `key`), come from node `node_id` and carry the upload's SHA-256
/// `upload_sha256`, sender_seq and version (map_ack_t.lcm). `ack` is filled whenever the bytes decode.
std::string checkMapAck(std::span<const std::uint8_t> bytes, const platform::HmacKey& key,
                        const MapUploadFields& fields, std::span<const std::uint8_t> upload_sha256,
                        map_ack_t* ack);

/// The name of a map_ack_t REASON_* value ("REASON_STALE_SEQUENCE" -> "stale sequence"), "unknown reason"
/// for another value.
std::string_view mapAckReasonName(std::int8_t reason);

/// Sender sequence from the wall clock: microseconds since the Unix epoch, so that uploads made one after
/// another from any host with a sane clock increase.
std::int64_t wallClockSequence();

}  // namespace fidpose::tools
