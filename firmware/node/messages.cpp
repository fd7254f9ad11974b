// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace fidpose::node {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double orNaN(const std::optional<double>& v) { return v.has_value() ? *v : kNaN; }
}  // namespace

std::int8_t poseStatusOf(TrackStatus status, std::size_t map_markers, int matched, bool was_lost) {
  switch (status) {
    case TrackStatus::kOk: return pose_t::STATUS_OK;
    case TrackStatus::kCoasting: return pose_t::STATUS_PREDICTED;
    case TrackStatus::kLost: break;
  }
  if (map_markers == 0) return pose_t::STATUS_NO_MAP;
  if (!was_lost) return pose_t::STATUS_LOST;  // the frame the track was lost
  if (matched == 0) return pose_t::STATUS_NO_MARKERS;
  // The target pose needs at least two markers' worth of corners that agree.
  if (matched == 1) return pose_t::STATUS_TOO_FEW_POINTS;
  return pose_t::STATUS_NOT_CONVERGED;
}

void fillPose(const TrackOutput& out, const PoseFrameInfo& info,
              const std::optional<InfluencingParams>& params, pose_t* msg) {
  msg->utime = info.utime;
  msg->frame_seq = info.frame_seq;
  msg->status = info.status;
  msg->map_version = info.map_version;
  msg->latency_us = info.latency_us;
  msg->cpu_us = info.cpu_us;
  msg->full_frame_search = out.searched_full_frame ? 1 : 0;
  msg->window_frames = out.window_frames_used;
  msg->tone_gamma = info.tone_gamma;
  msg->variance_factor = info.status == pose_t::STATUS_OK ? out.variance_factor : kNaN;
  const bool has_pose = info.status == pose_t::STATUS_OK || info.status == pose_t::STATUS_PREDICTED;
  if (has_pose) {
    Eigen::Quaterniond q(out.T_C_T.linear());
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    msg->q_C_T_wxyz[0] = q.w();
    msg->q_C_T_wxyz[1] = q.x();
    msg->q_C_T_wxyz[2] = q.y();
    msg->q_C_T_wxyz[3] = q.z();
    for (int i = 0; i < 3; ++i) msg->t_C_T_m[i] = out.T_C_T.translation()[i];
    // Row-major, [x y z rx ry rz]: position error in C, then rotation vector of R_true R_hat^T in C.
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) msg->cov_C_T[6 * r + c] = out.cov(r, c);
    }
    msg->markers_used = out.markers_used;
    msg->points_used = out.points_used;
    msg->reproj_rms_px = out.reproj_rms_px;
  } else {
    std::fill(std::begin(msg->q_C_T_wxyz), std::end(msg->q_C_T_wxyz), kNaN);
    std::fill(std::begin(msg->t_C_T_m), std::end(msg->t_C_T_m), kNaN);
    std::fill(std::begin(msg->cov_C_T), std::end(msg->cov_C_T), kNaN);
    msg->markers_used = 0;
    msg->points_used = 0;
    msg->reproj_rms_px = kNaN;
  }
  if (has_pose && params.has_value()) {
    msg->alpha_rad = params->alpha_rad;
    msg->beta_rad = params->beta_rad;
    msg->alpha2_rad = orNaN(params->alpha2_rad);
    msg->alpha3_rad = orNaN(params->alpha3_rad);
    msg->long_z_m = params->long_z_m;
    msg->transv_x_m = params->transv_x_m;
    msg->dist_bar_m = params->dist_bar_m;
    msg->n_points = params->n_points;
    msg->dist_bc_m = params->dist_bc_m;
  } else {
    msg->alpha_rad = msg->beta_rad = msg->alpha2_rad = msg->alpha3_rad = kNaN;
    msg->long_z_m = msg->transv_x_m = msg->dist_bar_m = msg->dist_bc_m = kNaN;
    msg->n_points = 0;
  }
}

int fillDetections(const MarkerDetection* detections, int count, std::int64_t utime, std::int64_t frame_seq,
                   detections_t* msg) {
  msg->utime = utime;
  msg->frame_seq = frame_seq;
  const int kept = std::min(count, static_cast<int>(detections_t::MAX_MARKERS));
  msg->num_markers = kept;
  msg->num_dropped = count - kept;
  for (int i = 0; i < detections_t::MAX_MARKERS; ++i) {
    marker_detection_t& m = msg->markers[i];
    if (i >= kept) {
      m = marker_detection_t{};
      continue;
    }
    const MarkerDetection& d = detections[i];
    const bool dots = d.kind == MarkerKind::kDots;
    m.id = d.id;
    m.kind = dots ? marker_detection_t::KIND_DOTS : marker_detection_t::KIND_DICTIONARY;
    m.dictionary = dots ? std::int8_t{-1} : static_cast<std::int8_t>(d.dictionary);
    m.corrected_bits = static_cast<std::int8_t>(std::clamp(d.corrected_bits, 0, 127));
    for (int k = 0; k < 4; ++k) {
      m.corners_px[k][0] = static_cast<float>(d.corners[k].x);
      m.corners_px[k][1] = static_cast<float>(d.corners[k].y);
      m.corner_sigma_px[k] = static_cast<float>(d.corner_sigma_px[k]);
    }
    m.decision_margin = static_cast<float>(d.margin);
  }
  return msg->num_dropped;
}

bool fillThumbnail(const ImageView& image, int scale, std::int64_t utime, std::int64_t frame_seq,
                   image_t* msg) {
  if (!image.valid() || scale < 1) return false;
  const int w = image.width / scale;
  const int h = image.height / scale;
  if (w < 1 || h < 1) return false;
  const std::size_t bytes = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (bytes > msg->data.capacity()) return false;
  msg->data.resize(bytes);  // within the capacity reserved at init: no allocation
  const int area = scale * scale;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      int sum = 0;
      for (int dy = 0; dy < scale; ++dy) {
        const std::uint8_t* row = image.row(v * scale + dy) + u * scale;
        for (int dx = 0; dx < scale; ++dx) sum += row[dx];
      }
      msg->data[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u)] =
          static_cast<std::uint8_t>(sum / area);
    }
  }
  msg->utime = utime;
  msg->frame_seq = frame_seq;
  msg->width = w;
  msg->height = h;
  msg->stride = w;
  msg->pixel_format = image_t::FORMAT_GRAY8;
  msg->scale = static_cast<std::int16_t>(scale);
  msg->num_bytes = static_cast<std::int32_t>(bytes);
  return true;
}

std::int8_t healthCaptureState(platform::CaptureState state, bool frames_in_window) {
  switch (state) {
    case platform::CaptureState::kClosed: return health_t::CAPTURE_STOPPED;
    case platform::CaptureState::kStreaming:
      return frames_in_window ? health_t::CAPTURE_STREAMING : health_t::CAPTURE_STALLED;
    case platform::CaptureState::kReopening: return health_t::CAPTURE_STALLED;
    case platform::CaptureState::kFailed: return health_t::CAPTURE_FAILED;
  }
  return health_t::CAPTURE_FAILED;
}

}  // namespace fidpose::node
