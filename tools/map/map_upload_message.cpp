// SPDX-License-Identifier: Apache-2.0
#include "tools/map/map_upload_message.hpp"

#include <chrono>
#include <climits>
#include <string>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

map_upload_t buildMapUpload(const MarkerMap& map, const MapUploadFields& fields) {
  if (map.size() > static_cast<std::size_t>(map_upload_t::MAX_MARKERS)) {
    throw ToolError("the map has " + std::to_string(map.size()) + " markers; an upload carries at most " +
                    std::to_string(map_upload_t::MAX_MARKERS));
  }
  if (fields.version <= 0) throw ToolError("map version must be > 0, got " + std::to_string(fields.version));
  if (fields.sender_seq <= 0) {
    throw ToolError("sender sequence must be > 0, got " + std::to_string(fields.sender_seq));
  }
  map_upload_t upload{};
  upload.utime = fields.utime;
  upload.sender_seq = fields.sender_seq;
  upload.key_id = fields.key_id;
  upload.node_id = fields.node_id;
  upload.version = fields.version;
  upload.num_markers = static_cast<std::int32_t>(map.size());
  upload.markers.resize(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& m = map.marker(i);
    map_marker_t& out = upload.markers[i];
    out.id = m.id;
    if (m.kind == MarkerKind::kDots) {
      out.kind = map_marker_t::KIND_DOTS;
      out.dictionary = -1;
    } else {
      out.kind = map_marker_t::KIND_DICTIONARY;
      out.dictionary = static_cast<std::int8_t>(m.dictionary);
    }
    out.side_m = m.side_m;
    const double sign = m.q_T_M.w() < 0.0 ? -1.0 : 1.0;
    out.q_T_M_wxyz[0] = sign * m.q_T_M.w();
    out.q_T_M_wxyz[1] = sign * m.q_T_M.x();
    out.q_T_M_wxyz[2] = sign * m.q_T_M.y();
    out.q_T_M_wxyz[3] = sign * m.q_T_M.z();
    for (int k = 0; k < 3; ++k) out.t_T_M_m[k] = m.t_T_M[k];
    for (int k = 0; k < 36; ++k) out.cov_T_M[k] = m.has_covariance ? m.cov_T_M(k / 6, k % 6) : 0.0;
  }
  return upload;
}

std::vector<std::uint8_t> encodeSignedMapUpload(const map_upload_t& upload, const platform::HmacKey& key) {
  const int size = upload.getEncodedSize();
  if (size <= 0) throw ToolError("map upload has no valid encoded size");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  const platform::EncodeResult encoded = platform::encodeInto(upload, bytes);
  if (!encoded.ok()) throw ToolError(std::string("cannot encode the map upload: ") + encoded.status.detail);
  const Status signed_status = platform::signMapUpload(key, bytes);
  if (!signed_status.ok())
    throw ToolError(std::string("cannot sign the map upload: ") + signed_status.detail);
  return bytes;
}

std::string checkMapAck(std::span<const std::uint8_t> bytes, const platform::HmacKey& key,
                        const MapUploadFields& fields, std::span<const std::uint8_t> upload_sha256,
                        map_ack_t* ack) {
  *ack = map_ack_t{};
  const Status decoded = platform::decodeChecked(bytes, 4096, ack);
  if (!decoded.ok()) return std::string("does not decode as a map_ack_t v2: ") + decoded.detail;
  if (ack->key_id == 0) return "unsigned";
  if (ack->key_id != fields.key_id) return "signed with key id " + std::to_string(ack->key_id) + ", not ours";
  if (!platform::verifyMapAck(key, bytes)) return "signature does not verify";
  if (ack->node_id != fields.node_id) {
    return "from node " + std::to_string(ack->node_id) + ", not node " + std::to_string(fields.node_id);
  }
  if (!platform::constantTimeEqual(upload_sha256, std::span<const std::uint8_t>(ack->upload_sha256))) {
    return "answers another upload (SHA-256 differs)";
  }
  if (ack->sender_seq != fields.sender_seq || ack->version != fields.version) {
    return "answers another sender_seq or version";
  }
  return {};
}

std::string_view mapAckReasonName(std::int8_t reason) {
  switch (reason) {
    case map_ack_t::REASON_ACCEPTED: return "accepted";
    case map_ack_t::REASON_TOO_LARGE: return "too large";
    case map_ack_t::REASON_MALFORMED: return "malformed";
    case map_ack_t::REASON_BAD_SIGNATURE: return "bad signature";
    case map_ack_t::REASON_STALE_SEQUENCE: return "stale sequence";
    case map_ack_t::REASON_STALE_VERSION: return "stale version";
    case map_ack_t::REASON_INVALID_VALUES: return "invalid values";
    case map_ack_t::REASON_DUPLICATE_MARKER: return "duplicate marker";
    case map_ack_t::REASON_STORAGE_FAILED: return "storage failed";
    case map_ack_t::REASON_BUSY: return "busy";
    case map_ack_t::REASON_WRONG_NODE: return "wrong node";
    default: return "unknown reason";
  }
}

std::int64_t wallClockSequence() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration_cast<std::chrono::microseconds>(now).count();
}

}  // namespace fidpose::tools
