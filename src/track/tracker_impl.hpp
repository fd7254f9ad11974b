// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>

#include "track/sliding_window.hpp"
#include "track/tracker.hpp"

namespace fidpose {

/// The tracker's state and logic behind Tracker (internal to the module).
class TrackerImpl {
 public:
  Status init(const TrackerConfig& config, const CameraModel& camera, const MarkerMap& map);
  bool predictRoi(std::int64_t t_us, PixelRect* roi) const;
  Status update(std::int64_t t_us, const MarkerDetection* detections, int count, bool full_frame,
                TrackOutput* out);
  void setMap(const MarkerMap& map);
  void reset();
  [[nodiscard]] TrackStatus status() const { return status_; }
  [[nodiscard]] std::uint64_t markersDropped() const { return dropped_; }

 private:
  // The constant-velocity prediction of the newest state at t_us and its 12x12 covariance; false when
  // there is no state or t_us is before it.
  bool predict(std::int64_t t_us, TrackState* x, Mat12* P) const;
  // True when t_us is more than max_coast_s after the newest frame: the motion model says nothing over
  // such a gap (and its prediction can be far off), so the window starts again from the frame.
  bool beyondCoast(std::int64_t t_us) const;
  // This frame's map markers as whitened blocks in frame_blocks_, each kept only when its corners fit
  // `T_ref` and `edge_shift_px` (the frame's own estimate; the window fits the frame's shift again); dot
  // markers take the vertex order that fits best. Returns the count.
  int gatherBlocks(const MarkerDetection* detections, int count, const Pose& T_ref, double variance_factor,
                   double edge_shift_px);
  // Starts the window from this frame's own estimate (acquisition, reacquisition, reset); with K = 1 also
  // the frame-by-frame velocity.
  void restart(std::int64_t t_us, const TargetPose& single, int blocks, bool tracking);
  void lose();

  TrackerConfig config_;
  const CameraModel* camera_ = nullptr;
  const MarkerMap* map_ = nullptr;
  bool initialised_ = false;
  TargetPoseEstimator estimator_;
  SlidingWindow window_;
  std::unique_ptr<ObservationBlock[]> frame_blocks_;
  TrackStatus status_ = TrackStatus::kLost;
  std::int64_t last_marker_t_us_ = 0;  ///< time of the last frame whose markers contributed
  int coast_frames_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace fidpose
