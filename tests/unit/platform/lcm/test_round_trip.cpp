// SPDX-License-Identifier: Apache-2.0
// Every message type survives encode -> decode with each field intact (the covariances and the signature
// bit for bit), and the documented wire facts hold: fixed sizes, the signature at the end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "test_messages.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

constexpr std::size_t kLimit = 64u << 20;

template <typename A, typename B>
bool sameBytes(const A& a, const B& b) {
  static_assert(sizeof(A) == sizeof(B));
  return std::memcmp(&a, &b, sizeof(A)) == 0;
}

// Encodes with a FixedEncoder, decodes with decodeChecked, and checks that the decoded message encodes to
// the same bytes (a field dropped by decode would change them).
template <typename Msg>
Msg roundTrip(const Msg& in) {
  FixedEncoder encoder;
  REQUIRE(encoder.init(static_cast<std::size_t>(in.getEncodedSize())).ok());
  const EncodeResult encoded = encoder.encode(in);
  REQUIRE(encoded.ok());
  REQUIRE(encoded.size == static_cast<std::size_t>(in.getEncodedSize()));
  const std::vector<std::uint8_t> wire(encoder.bytes().begin(), encoder.bytes().end());
  Msg out{};
  const Status decoded = decodeChecked(std::span<const std::uint8_t>(wire), kLimit, &out);
  INFO(decoded.detail);
  REQUIRE(decoded.ok());
  CHECK(test::encodeToVector(out) == wire);
  return out;
}

}  // namespace

TEST_CASE("pose round trip keeps every field", "[platform_lcm]") {
  const pose_t in = test::makePose(1);
  const pose_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.frame_seq == in.frame_seq);
  CHECK(out.status == in.status);
  CHECK(sameBytes(out.q_C_T_wxyz, in.q_C_T_wxyz));
  CHECK(sameBytes(out.t_C_T_m, in.t_C_T_m));
  CHECK(sameBytes(out.cov_C_T, in.cov_C_T));
  CHECK(out.cov_C_T[6 * 1 + 4] == in.cov_C_T[6 * 4 + 1]);  // row-major symmetric survives
  CHECK(out.markers_used == in.markers_used);
  CHECK(out.points_used == in.points_used);
  CHECK(out.reproj_rms_px == in.reproj_rms_px);
  CHECK(out.alpha_rad == in.alpha_rad);
  CHECK(out.beta_rad == in.beta_rad);
  CHECK(std::isnan(out.alpha2_rad));
  CHECK(out.alpha3_rad == in.alpha3_rad);
  CHECK(out.long_z_m == in.long_z_m);
  CHECK(out.transv_x_m == in.transv_x_m);
  CHECK(out.dist_bar_m == in.dist_bar_m);
  CHECK(out.n_points == in.n_points);
  CHECK(out.dist_bc_m == in.dist_bc_m);
  CHECK(out.map_version == in.map_version);
}

TEST_CASE("detections round trip at capacity keeps every marker", "[platform_lcm]") {
  const detections_t in = test::makeDetections(2, detections_t::MAX_MARKERS);
  const detections_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.frame_seq == in.frame_seq);
  CHECK(out.num_markers == in.num_markers);
  CHECK(out.num_dropped == in.num_dropped);
  for (int i = 0; i < in.num_markers; ++i) {
    INFO("marker " << i);
    CHECK(out.markers[i].id == in.markers[i].id);
    CHECK(out.markers[i].kind == in.markers[i].kind);
    CHECK(out.markers[i].dictionary == in.markers[i].dictionary);
    CHECK(out.markers[i].corrected_bits == in.markers[i].corrected_bits);
    CHECK(sameBytes(out.markers[i].corners_px, in.markers[i].corners_px));
    CHECK(sameBytes(out.markers[i].corner_sigma_px, in.markers[i].corner_sigma_px));
    CHECK(out.markers[i].decision_margin == in.markers[i].decision_margin);
  }
}

TEST_CASE("health round trip keeps every field", "[platform_lcm]") {
  const health_t in = test::makeHealth(3);
  const health_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.uptime_us == in.uptime_us);
  CHECK(out.capture_state == in.capture_state);
  CHECK(out.frames_captured == in.frames_captured);
  CHECK(out.frames_processed == in.frames_processed);
  CHECK(out.frames_dropped == in.frames_dropped);
  CHECK(out.poses_ok == in.poses_ok);
  CHECK(out.markers_dropped == in.markers_dropped);
  CHECK(out.capacity_overflows == in.capacity_overflows);
  CHECK(out.publish_failures == in.publish_failures);
  CHECK(out.fps == in.fps);
  CHECK(out.stats_window_ms == in.stats_window_ms);
  CHECK(out.latency_p50_us == in.latency_p50_us);
  CHECK(out.latency_p99_us == in.latency_p99_us);
  CHECK(out.latency_max_us == in.latency_max_us);
  CHECK(out.map_version == in.map_version);
  CHECK(out.map_markers == in.map_markers);
  CHECK(out.map_uploads_accepted == in.map_uploads_accepted);
  CHECK(out.map_uploads_rejected == in.map_uploads_rejected);
  CHECK(out.heap_init_bytes == in.heap_init_bytes);
  CHECK(out.rss_bytes == in.rss_bytes);
  CHECK(out.frame_path_allocations == in.frame_path_allocations);
}

TEST_CASE("image round trip keeps geometry and pixels", "[platform_lcm]") {
  const image_t in = test::makeImage(4, 61, 17, 64);
  const image_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.frame_seq == in.frame_seq);
  CHECK(out.width == 61);
  CHECK(out.height == 17);
  CHECK(out.stride == 64);
  CHECK(out.pixel_format == image_t::FORMAT_GRAY8);
  CHECK(out.scale == in.scale);
  CHECK(out.num_bytes == 64 * 17);
  CHECK(out.data == in.data);
  CHECK(imageEncodedSize(64 * 17) == static_cast<std::size_t>(in.getEncodedSize()));
}

TEST_CASE("map upload round trip keeps poses covariances and signature", "[platform_lcm]") {
  const map_upload_t in = test::makeMapUpload(5, 9);
  const map_upload_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.sender_seq == in.sender_seq);
  CHECK(out.key_id == in.key_id);
  CHECK(out.version == in.version);
  REQUIRE(out.num_markers == 9);
  REQUIRE(out.markers.size() == 9);
  for (std::size_t i = 0; i < 9; ++i) {
    INFO("marker " << i);
    CHECK(out.markers[i].id == in.markers[i].id);
    CHECK(out.markers[i].kind == in.markers[i].kind);
    CHECK(out.markers[i].dictionary == in.markers[i].dictionary);
    CHECK(out.markers[i].side_m == in.markers[i].side_m);
    CHECK(sameBytes(out.markers[i].q_T_M_wxyz, in.markers[i].q_T_M_wxyz));
    CHECK(sameBytes(out.markers[i].t_T_M_m, in.markers[i].t_T_M_m));
    CHECK(sameBytes(out.markers[i].cov_T_M, in.markers[i].cov_T_M));
  }
  CHECK(sameBytes(out.signature, in.signature));
  CHECK(mapUploadEncodedSize(9) == static_cast<std::size_t>(in.getEncodedSize()));
}

TEST_CASE("map ack round trip keeps reason and text", "[platform_lcm]") {
  const map_ack_t in = test::makeMapAck(6);
  const map_ack_t out = roundTrip(in);
  CHECK(out.utime == in.utime);
  CHECK(out.sender_seq == in.sender_seq);
  CHECK(out.version == in.version);
  CHECK(out.accepted == 0);
  CHECK(out.reason == map_ack_t::REASON_INVALID_VALUES);
  CHECK(out.active_version == in.active_version);
  CHECK(mapAckReasonText(out) == "marker 12: covariance not positive semi-definite");
}

TEST_CASE("map ack reason text is cut to 63 bytes and NUL terminated", "[platform_lcm]") {
  map_ack_t ack{};
  std::memset(ack.reason_text, 'x', sizeof(ack.reason_text));
  setMapAckReasonText(std::string(100, 'a'), &ack);
  CHECK(mapAckReasonText(ack) == std::string(63, 'a'));
  CHECK(ack.reason_text[63] == 0);
  setMapAckReasonText("ok", &ack);
  CHECK(mapAckReasonText(ack) == "ok");
  CHECK(ack.reason_text[10] == 0);  // the old text is cleared, not left behind the NUL
}

TEST_CASE("the map signature covers every byte before it and is the last field", "[platform_lcm]") {
  const map_upload_t msg = test::makeMapUpload(7, 3);
  const std::vector<std::uint8_t> wire = test::encodeToVector(msg);
  const auto signed_bytes = mapUploadSignedBytes(wire);
  const auto signature = mapUploadSignature(wire);
  REQUIRE(signature.size() == kMapSignatureBytes);
  CHECK(std::memcmp(signature.data(), msg.signature, kMapSignatureBytes) == 0);
  CHECK(signed_bytes.data() == wire.data());
  CHECK(signed_bytes.size() + kMapSignatureBytes == wire.size());

  // Changing the signature leaves the signed bytes as they were; changing any other field does not.
  map_upload_t resigned = msg;
  resigned.signature[0] ^= 0xff;
  const std::vector<std::uint8_t> wire_resigned = test::encodeToVector(resigned);
  CHECK(std::equal(signed_bytes.begin(), signed_bytes.end(), wire_resigned.begin()));
  map_upload_t moved = msg;
  moved.markers[2].cov_T_M[35] *= 2.0;
  const std::vector<std::uint8_t> wire_moved = test::encodeToVector(moved);
  CHECK_FALSE(std::equal(signed_bytes.begin(), signed_bytes.end(), wire_moved.begin()));
  CHECK(mapUploadSignedBytes(std::span<const std::uint8_t>(wire.data(), 39)).empty());
}

TEST_CASE("fixed layout messages have the documented constant sizes", "[platform_lcm]") {
  CHECK(MessageRules<detections_t>::encodedSize() == 3808);  // detections_t.lcm states it
  CHECK(sizeof(detections_t{}.markers) / sizeof(marker_detection_t) ==
        static_cast<std::size_t>(detections_t::MAX_MARKERS));
  // The size does not depend on the content: an empty and a full message encode alike.
  CHECK(static_cast<std::size_t>(test::makeDetections(1, 0).getEncodedSize()) ==
        MessageRules<detections_t>::encodedSize());
  CHECK(MessageRules<pose_t>::encodedSize() == static_cast<std::size_t>(test::makePose(1).getEncodedSize()));
  CHECK(MessageRules<health_t>::encodedSize() ==
        static_cast<std::size_t>(test::makeHealth(1).getEncodedSize()));
  CHECK(MessageRules<map_ack_t>::encodedSize() ==
        static_cast<std::size_t>(test::makeMapAck(1).getEncodedSize()));
}
