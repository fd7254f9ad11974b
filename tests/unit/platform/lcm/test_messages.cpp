// SPDX-License-Identifier: Apache-2.0
#include "test_messages.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "platform/lcm/map_messages.hpp"

namespace fidpose::test {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

void fillQuaternion(std::mt19937& rng, double q[4]) {
  double n = 0.0;
  for (int k = 0; k < 4; ++k) {
    q[k] = uniform(rng, -1.0, 1.0);
    n += q[k] * q[k];
  }
  n = std::sqrt(n);
  const double sign = q[0] < 0 ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k) q[k] *= sign / n;
}

// A symmetric covariance whose every element differs, row-major.
void fillCovariance(std::mt19937& rng, double cov[36]) {
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      const double v = i == j ? uniform(rng, 1e-6, 1e-3) : uniform(rng, -1e-7, 1e-7);
      cov[6 * i + j] = v;
      cov[6 * j + i] = v;
    }
  }
}

}  // namespace

pose_t makePose(std::uint32_t seed) {
  std::mt19937 rng(seed);
  pose_t m{};
  m.utime = 1'700'000'000'000'000LL + seed;
  m.frame_seq = 12345 + seed;
  m.status = pose_t::STATUS_OK;
  fillQuaternion(rng, m.q_C_T_wxyz);
  for (double& t : m.t_C_T_m) t = uniform(rng, -5.0, 5.0);
  fillCovariance(rng, m.cov_C_T);
  m.markers_used = 7;
  m.points_used = 28;
  m.reproj_rms_px = uniform(rng, 0.05, 0.5);
  m.alpha_rad = uniform(rng, 0.0, 1.5);
  m.beta_rad = uniform(rng, 0.0, 1.5);
  m.alpha2_rad = std::numeric_limits<double>::quiet_NaN();  // no rotational motion
  m.alpha3_rad = uniform(rng, 0.0, 1.5);
  m.long_z_m = uniform(rng, 0.0, 1.0);
  m.transv_x_m = uniform(rng, 0.0, 1.0);
  m.dist_bar_m = uniform(rng, 0.0, 1.0);
  m.n_points = 28;
  m.dist_bc_m = uniform(rng, 0.5, 10.0);
  m.map_version = 3;
  return m;
}

detections_t makeDetections(std::uint32_t seed, int num_markers) {
  std::mt19937 rng(seed);
  detections_t m{};
  m.utime = 1'700'000'000'000'000LL + seed;
  m.frame_seq = 777 + seed;
  m.num_markers = num_markers;
  m.num_dropped = 2;
  for (int i = 0; i < num_markers; ++i) {
    marker_detection_t& d = m.markers[i];
    d.id = i * 3 + 1;
    d.kind = i % 5 == 4 ? marker_detection_t::KIND_DOTS : marker_detection_t::KIND_DICTIONARY;
    d.dictionary = static_cast<std::int8_t>(d.kind == marker_detection_t::KIND_DOTS ? -1 : 20);
    d.corrected_bits = static_cast<std::int8_t>(i % 3);
    for (auto& corner : d.corners_px) {
      corner[0] = static_cast<float>(uniform(rng, 0.0, 2207.0));
      corner[1] = static_cast<float>(uniform(rng, 0.0, 1241.0));
    }
    for (float& s : d.corner_sigma_px) s = static_cast<float>(uniform(rng, 0.01, 0.3));
    d.decision_margin = static_cast<float>(uniform(rng, 0.3, 1.0));
  }
  return m;
}

health_t makeHealth(std::uint32_t seed) {
  health_t m{};
  m.utime = 5'000'000 + seed;
  m.uptime_us = 4'000'000 + seed;
  m.capture_state = health_t::CAPTURE_STREAMING;
  m.frames_captured = 1000 + seed;
  m.frames_processed = 990 + seed;
  m.frames_dropped = 10;
  m.poses_ok = 950;
  m.markers_dropped = 4;
  m.capacity_overflows = 1;
  m.publish_failures = 0;
  m.fps = 14.9f;
  m.stats_window_ms = 1000;
  m.latency_p50_us = 21000;
  m.latency_p99_us = 39000;
  m.latency_max_us = 45000;
  m.map_version = 3;
  m.map_markers = 24;
  m.map_uploads_accepted = 2;
  m.map_uploads_rejected = 1;
  m.heap_init_bytes = 48 << 20;
  m.rss_bytes = 61 << 20;
  m.frame_path_allocations = 0;
  return m;
}

image_t makeImage(std::uint32_t seed, int width, int height, int stride) {
  std::mt19937 rng(seed);
  image_t m{};
  m.utime = 9'000'000 + seed;
  m.frame_seq = 42;
  m.width = width;
  m.height = height;
  m.stride = stride;
  m.pixel_format = image_t::FORMAT_GRAY8;
  m.scale = 4;
  m.num_bytes = stride * height;
  m.data.resize(static_cast<std::size_t>(m.num_bytes));
  for (auto& b : m.data) b = static_cast<std::uint8_t>(rng());
  return m;
}

map_upload_t makeMapUpload(std::uint32_t seed, int num_markers) {
  std::mt19937 rng(seed);
  map_upload_t m{};
  m.utime = 1'700'000'000'000'000LL;
  m.sender_seq = 100 + seed;
  m.key_id = 1;
  m.version = 4;
  m.num_markers = num_markers;
  m.markers.resize(static_cast<std::size_t>(num_markers));
  for (int i = 0; i < num_markers; ++i) {
    map_marker_t& k = m.markers[static_cast<std::size_t>(i)];
    k.id = i;
    k.kind = map_marker_t::KIND_DICTIONARY;
    k.dictionary = 10;
    k.side_m = 0.1 + 0.01 * i;
    fillQuaternion(rng, k.q_T_M_wxyz);
    for (double& t : k.t_T_M_m) t = uniform(rng, -1.0, 1.0);
    fillCovariance(rng, k.cov_T_M);
  }
  for (auto& b : m.signature) b = static_cast<std::uint8_t>(rng());
  return m;
}

map_ack_t makeMapAck(std::uint32_t seed) {
  map_ack_t m{};
  m.utime = 8'000'000 + seed;
  m.sender_seq = 100 + seed;
  m.version = 4;
  m.accepted = 0;
  m.reason = map_ack_t::REASON_INVALID_VALUES;
  m.active_version = 3;
  platform::setMapAckReasonText("marker 12: covariance not positive semi-definite", &m);
  return m;
}

}  // namespace fidpose::test
