// SPDX-License-Identifier: Apache-2.0
// Filling the node's messages: pose_t from the tracker's output (quaternion w >= 0, row-major covariance,
// NaN where the status has no pose), detections_t with its capacity, thumbnails, status mapping.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "firmware/node/messages.hpp"
#include "geometry/so3.hpp"
#include "platform/lcm/fixed_encoder.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

TrackOutput okOutput() {
  TrackOutput out;
  out.status = TrackStatus::kOk;
  out.T_C_T = Pose::Identity();
  out.T_C_T.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d(0.0, 0.6, 0.8)).toRotationMatrix();
  out.T_C_T.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out.cov(r, c) = 10.0 * r + c;
  out.markers_used = 3;
  out.points_used = 12;
  out.reproj_rms_px = 0.25;
  out.searched_full_frame = false;
  out.window_frames_used = 6;
  out.variance_factor = 1.75;
  return out;
}

}  // namespace

TEST_CASE("pose_t carries the tracker's pose in DESIGN's convention", "[firmware_node][messages]") {
  const TrackOutput out = okOutput();
  PoseFrameInfo info;
  info.utime = 123;
  info.frame_seq = 7;
  info.status = pose_t::STATUS_OK;
  info.map_version = 4;
  info.latency_us = 900;
  info.cpu_us = 800;
  info.tone_gamma = 2.2;
  InfluencingParams params;
  params.alpha_rad = 0.3;
  params.n_points = 12;
  pose_t msg{};
  fillPose(out, info, params, &msg);
  CHECK(msg.q_C_T_wxyz[0] >= 0.0);
  const Eigen::Quaterniond q(msg.q_C_T_wxyz[0], msg.q_C_T_wxyz[1], msg.q_C_T_wxyz[2], msg.q_C_T_wxyz[3]);
  CHECK((q.toRotationMatrix() - out.T_C_T.linear()).norm() < 1e-12);
  CHECK(msg.t_C_T_m[2] == 1.5);
  CHECK(msg.cov_C_T[6 * 2 + 5] == 25.0);  // row 2, column 5
  CHECK(msg.cov_C_T[6 * 5 + 2] == 52.0);
  CHECK(msg.markers_used == 3);
  CHECK(msg.points_used == 12);
  CHECK(msg.full_frame_search == 0);
  CHECK(msg.window_frames == 6);
  CHECK(msg.map_version == 4);
  CHECK(msg.latency_us == 900);
  CHECK(msg.cpu_us == 800);
  CHECK(msg.tone_gamma == 2.2);  // the noise model behind the covariance
  CHECK(msg.variance_factor == 1.75);
  CHECK(msg.alpha_rad == 0.3);
  CHECK(std::isnan(msg.alpha2_rad));  // no velocity given
  CHECK(msg.n_points == 12);
  std::vector<std::uint8_t> buf(platform::MessageRules<pose_t>::encodedSize());
  const platform::EncodeResult enc = platform::encodeInto(msg, std::span<std::uint8_t>(buf));
  REQUIRE(enc.ok());
  pose_t back{};
  REQUIRE(
      platform::decodeChecked(std::span<const std::uint8_t>(buf.data(), enc.size), buf.size(), &back).ok());
  CHECK(back.frame_seq == 7);
  CHECK(back.cov_C_T[17] == msg.cov_C_T[17]);
}

TEST_CASE("a pose without measurement is NaN with zero counts", "[firmware_node][messages]") {
  TrackOutput out = okOutput();
  out.status = TrackStatus::kLost;
  PoseFrameInfo info;
  info.status = poseStatusOf(out.status, 10, 0, true);
  CHECK(info.status == pose_t::STATUS_NO_MARKERS);
  pose_t msg{};
  fillPose(out, info, std::nullopt, &msg);
  CHECK(std::isnan(msg.t_C_T_m[0]));
  CHECK(std::isnan(msg.cov_C_T[0]));
  CHECK(std::isnan(msg.alpha_rad));
  CHECK(std::isnan(msg.variance_factor));  // no measurement, no factor
  CHECK(msg.tone_gamma == 1.0);
  CHECK(msg.markers_used == 0);
  CHECK(msg.n_points == 0);
}

TEST_CASE("tracker states map onto pose_t statuses", "[firmware_node][messages]") {
  CHECK(poseStatusOf(TrackStatus::kOk, 5, 3, true) == pose_t::STATUS_OK);
  CHECK(poseStatusOf(TrackStatus::kCoasting, 5, 0, false) == pose_t::STATUS_PREDICTED);
  CHECK(poseStatusOf(TrackStatus::kLost, 0, 0, true) == pose_t::STATUS_NO_MAP);
  CHECK(poseStatusOf(TrackStatus::kLost, 5, 0, false) == pose_t::STATUS_LOST);
  CHECK(poseStatusOf(TrackStatus::kLost, 5, 1, true) == pose_t::STATUS_TOO_FEW_POINTS);
  CHECK(poseStatusOf(TrackStatus::kLost, 5, 3, true) == pose_t::STATUS_NOT_CONVERGED);
}

TEST_CASE("detections beyond the message's capacity are counted as dropped", "[firmware_node][messages]") {
  std::vector<MarkerDetection> dets(70);
  for (int i = 0; i < 70; ++i) {
    dets[static_cast<std::size_t>(i)].id = i;
    dets[static_cast<std::size_t>(i)].dictionary = DictionaryId::DICT_6X6_250;
    dets[static_cast<std::size_t>(i)].corners[2] = {10.5 + i, 20.25};
    dets[static_cast<std::size_t>(i)].corner_sigma_px[2] = 0.125;
    dets[static_cast<std::size_t>(i)].margin = 0.5;
  }
  dets[1].kind = MarkerKind::kDots;
  detections_t msg{};
  CHECK(fillDetections(dets.data(), 70, 55, 9, &msg) == 6);
  CHECK(msg.num_markers == 64);
  CHECK(msg.num_dropped == 6);
  CHECK(msg.markers[3].id == 3);
  CHECK(msg.markers[3].dictionary == static_cast<std::int8_t>(DictionaryId::DICT_6X6_250));
  CHECK(msg.markers[3].corners_px[2][0] == 13.5f);
  CHECK(msg.markers[3].corner_sigma_px[2] == 0.125f);
  CHECK(msg.markers[1].kind == marker_detection_t::KIND_DOTS);
  CHECK(msg.markers[1].dictionary == -1);
  CHECK(fillDetections(dets.data(), 2, 56, 10, &msg) == 0);
  CHECK(msg.num_markers == 2);
  CHECK(msg.markers[5].id == 0);  // unused slots zeroed
}

TEST_CASE("a thumbnail is the box mean and never grows its vector", "[firmware_node][messages]") {
  std::vector<std::uint8_t> pixels(8 * 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      pixels[static_cast<std::size_t>(y * 8 + x)] = static_cast<std::uint8_t>(x < 4 ? 10 : 30 + y);
  const ImageView view{pixels.data(), 8, 4, 8};
  image_t msg{};
  msg.data.reserve(8);
  REQUIRE(fillThumbnail(view, 2, 1, 2, &msg));
  CHECK(msg.width == 4);
  CHECK(msg.height == 2);
  CHECK(msg.num_bytes == 8);
  CHECK(msg.scale == 2);
  CHECK(msg.data[0] == 10);
  CHECK(msg.data[3] == 30);  // (30 + 30 + 31 + 31) / 4
  CHECK(msg.data[7] == 32);
  image_t small{};
  small.data.reserve(2);
  CHECK_FALSE(fillThumbnail(view, 2, 1, 2, &small));  // would need 8 bytes
  CHECK(small.num_bytes == 0);
}

TEST_CASE("capture states map onto health_t states", "[firmware_node][messages]") {
  CHECK(healthCaptureState(platform::CaptureState::kStreaming, true) == health_t::CAPTURE_STREAMING);
  CHECK(healthCaptureState(platform::CaptureState::kStreaming, false) == health_t::CAPTURE_STALLED);
  CHECK(healthCaptureState(platform::CaptureState::kReopening, true) == health_t::CAPTURE_STALLED);
  CHECK(healthCaptureState(platform::CaptureState::kFailed, false) == health_t::CAPTURE_FAILED);
  CHECK(healthCaptureState(platform::CaptureState::kClosed, false) == health_t::CAPTURE_STOPPED);
}
