// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>

#include "camera/camera_model.hpp"
#include "core/geometry2d.hpp"
#include "core/status.hpp"
#include "detect/detection.hpp"
#include "estimate/pose_refine.hpp"
#include "estimate/target_pose.hpp"
#include "geometry/pose.hpp"
#include "map/marker_map.hpp"

namespace fidpose {

/// Where the tracker stands.
enum class TrackStatus : std::uint8_t {
  kLost = 0,      ///< no pose: the next frame is searched whole
  kOk = 1,        ///< this frame's markers gave the pose
  kCoasting = 2,  ///< no (usable) markers this frame: the pose is the motion model's prediction
};

/// Sizes and tuning of the tracker; everything is allocated by init() from these.
struct TrackerConfig {
  /// K: frames in the sliding-window bundle adjustment, 1..64. With K = 1 the pose is frame by frame (the
  /// velocity, from the last two poses, serves the prediction only); with K >= 2 the oldest frame is
  /// marginalised into a prior when a new one comes, so no information is thrown away.
  int window_frames = 8;
  int max_markers = 64;  ///< markers per frame kept in the window (more are dropped, counted)
  /// Process noise of the constant-velocity model: white acceleration spectral densities
  /// (m^2/s^3 and rad^2/s^3).
  double accel_psd = 1e-3;
  double angular_accel_psd = 1e-3;
  int max_coast_frames = 5;  ///< up to this many frames in a row without markers coast; the next is LOST
  /// A frame more than this long after the last one with markers is LOST; a frame with markers more than
  /// this long after the newest one starts the window again from its own estimate (the motion model says
  /// nothing over such a gap).
  double max_coast_s = 0.5;
  /// Search only the predicted region of interest while tracking (false: every frame is searched whole).
  bool roi_search = true;
  double roi_margin_px = 24.0;  ///< added around the predicted markers' box (plus 3 sigma of the prediction)
  int max_iterations = 10;      ///< Gauss-Newton iterations of the window per frame
};

/// What the tracker reports for one frame. Pose and covariance in DESIGN.md's convention
/// ([x y z rx ry rz], position error in C, metres, and rotation vector of R_true R_est^T in C, radians).
struct TrackOutput {
  TrackStatus status = TrackStatus::kLost;
  std::int64_t t_us = 0;
  Pose T_C_T = Pose::Identity();
  PoseCovariance cov = PoseCovariance::Zero();
  /// [rate of T_C_T's translation (m/s); angular velocity w with dR_C_T/dt = [w]x R_C_T (rad/s)], in C.
  Eigen::Matrix<double, 6, 1> velocity_C = Eigen::Matrix<double, 6, 1>::Zero();
  int markers_used = 0;             ///< this frame's markers with full weight in the window
  int points_used = 0;              ///< their corners
  double reproj_rms_px = 0.0;       ///< RMS pixel residual of those corners at the published pose
  bool searched_full_frame = true;  ///< the detections came from a full-frame search
  int window_frames_used = 0;       ///< frames in the window that solved this pose
  /// The a-posteriori variance factor of this frame's corner covariances (TargetPose::variance_factor),
  /// 1 when its chi-square test passed; meaningful with status kOk.
  double variance_factor = 1.0;
  TargetPose single_frame;  ///< this frame's own estimate (status kOk only)
  bool single_frame_valid = false;
};

class TrackerImpl;

/// The spacecraft paper's step D in incremental form: a constant-velocity motion model predicts the pose
/// at the next frame (region-of-interest search, initial guess), and a sliding-window bundle adjustment
/// over the last K frames with the map fixed estimates the current pose. Allocation-free after init().
///
///     Tracker tracker;
///     tracker.init(config, camera, map);
///     PixelRect roi;
///     bool use_roi = tracker.predictRoi(t_us, &roi);   // false: search the whole frame
///     ... detect ...
///     TrackOutput out;
///     tracker.update(t_us, detections, n, !use_roi, &out);
class Tracker {
 public:
  Tracker();
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// Checks the config and allocates everything. `camera` and `map` are borrowed and must outlive the
  /// tracker (or be replaced with setMap()).
  Status init(const TrackerConfig& config, const CameraModel& camera, const MarkerMap& map);
  /// Where to search the frame at `t_us`: the box of the map's markers predicted in view, widened by the
  /// margin and the prediction's uncertainty, clipped to the image. False when the whole frame must be
  /// searched (LOST, or the prediction is too uncertain or covers most of the image).
  bool predictRoi(std::int64_t t_us, PixelRect* roi) const;
  /// Takes a frame's detections and produces the frame's pose. Never allocates. The frame's own estimate
  /// (TargetPoseEstimator) acquires, gates the markers (those its consensus rejects stay out) and checks the
  /// prediction (a disagreement beyond the 99.9 % quantile restarts the window from the frame). Fails,
  /// state kept, with kInvalidArgument for bad arguments (no output, a negative count) and with kRefused for
  /// a time not after the newest frame in the window (a caller that wants the frame anyway reset()s and
  /// updates again); what became of the track is out->status. Any int64 time is safe (no overflow).
  Status update(std::int64_t t_us, const MarkerDetection* detections, int count, bool full_frame,
                TrackOutput* out);
  /// Replaces the map (at a frame boundary); the window is emptied and the state becomes LOST.
  Status setMap(const MarkerMap& map);
  /// Forgets the motion and the window: LOST.
  void reset();
  [[nodiscard]] TrackStatus status() const;
  [[nodiscard]] std::uint64_t markersDropped() const;

 private:
  std::unique_ptr<TrackerImpl> impl_;
};

}  // namespace fidpose
