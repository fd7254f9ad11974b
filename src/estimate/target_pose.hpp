// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include "camera/camera_model.hpp"
#include "core/fixed_vector.hpp"
#include "core/status.hpp"
#include "detect/detection.hpp"
#include "estimate/pose_refine.hpp"
#include "map/marker_map.hpp"
#include "pose/correspondence.hpp"
#include "pose/ransac.hpp"

namespace fidpose {

/// The pose of a target (a marker map) from one frame's detections.
struct TargetPose {
  RefineResult refined;     ///< T_C_T with covariance (DESIGN.md convention), chi2, rms, inliers
  int markers_matched = 0;  ///< detections found in the map
  int markers_used = 0;     ///< markers whose corners are inliers of the final pose
  int ransac_iterations = 0;
  int dof = 0;  ///< degrees of freedom of refined.chi2: two per corner used, less the pose's six and the
                ///< edge shift when one was fitted
  /// The a-posteriori variance factor: when the chi-square test of the consensus markers' fit fails at
  /// 95 % (the corners scatter about the pose more than their covariances say: an imaging chain the corner
  /// model does not know), the markers' median chi-square over its expectation (robust to the few markers
  /// that are wrong), else 1. Every marker's corner covariance was scaled by it before the markers were
  /// judged and the pose refined, so refined.cov holds it; so should every other use of this frame's
  /// corner covariances (the tracker's window does).
  double variance_factor = 1.0;
};

/// The 95 % quantile of the chi-square distribution with `dof` >= 1 degrees of freedom (Wilson and
/// Hilferty's cube-root approximation: within 1 % from 3 degrees of freedom up).
double chiSquare95(int dof);

/// Estimates T_C_T from detections against a marker map: the detected corners of the map's markers enter
/// P3P-RANSAC (dot markers as rotation-symmetric groups whose vertex order the consensus decides), the
/// inlier markers are refined by refinePose on their joint corner covariances. Sized at init for at most
/// `max_markers` markers per frame; estimate() then allocates nothing.
class TargetPoseEstimator {
 public:
  /// Sizes the estimator for `max_markers` markers per frame (1..65536). Whatever the options say, RANSAC
  /// runs without its final polish and with at most one round of local optimisation (the refinement
  /// polishes), and the refinement with RefineOptions::stop_on_predicted_decrease and fit_edge_shift.
  Status init(int max_markers, const RansacOptions& ransac = {}, const RefineOptions& refine = {});

  /// Detections not in the map are ignored (counted out of markers_matched). kNotFound when fewer than
  /// two markers' worth of corners agree on a pose.
  Status estimate(const CameraModel& camera, const MarkerMap& map, const MarkerDetection* detections,
                  int count, TargetPose* pose);

 private:
  int max_markers_ = 0;
  RansacOptions ransac_options_;
  RefineOptions refine_options_;
  PoseRansac ransac_;
  FixedVector<Correspondence> correspondences_;
  std::unique_ptr<ObservationBlock[]> blocks_;  ///< every matched marker
  std::unique_ptr<ObservationBlock[]> active_;  ///< the markers of the current refinement
  std::unique_ptr<std::uint8_t[]> selected_;    ///< per block: in the current refinement
  std::unique_ptr<double[]> chi2_;              ///< per block: its chi-square about the current pose
  std::unique_ptr<double[]> chi2_scratch_;      ///< for the median of chi2_
  FixedVector<int> detection_of_group_;         ///< group g of the correspondences -> detection index
  FixedVector<int> marker_of_group_;            ///< group g -> map marker index
};

}  // namespace fidpose
