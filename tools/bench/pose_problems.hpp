// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include "camera/camera_model.hpp"
#include "detect/detection.hpp"
#include "geometry/pose.hpp"
#include "map/marker_map.hpp"

namespace fidpose::tools {

/// The camera of the pose benchmark: 1280x960, f = 1000 px, principal point at the centre, mild
/// radial-tangential distortion (k1 -0.05, k2 0.01), so that every method has to model the lens.
CameraModel poseBenchCamera();

/// One synthetic pose problem: a target seen at a known pose, its detected corners with Gaussian noise
/// of known sigma, and the same corners as the flat 2D-3D lists OpenCV's solvers take.
struct PoseProblem {
  Pose T_C_T = Pose::Identity();            ///< the truth (the target's or the single marker's pose)
  std::vector<MarkerDetection> detections;  ///< corners with noise, sigma and joint covariance set
  std::vector<Eigen::Vector3d> points_T;    ///< every corner in the target frame, metres
  std::vector<Eigen::Vector2d> pixels;      ///< the same corners as detected, pixels (OpenCV convention)
};

/// What the problems look like.
struct PoseProblemSpec {
  double distance_min_m = 0.5;  ///< distance of the target from the camera, uniform in [min, max]
  double distance_max_m = 2.0;
  double max_tilt_rad = 0.785;  ///< angle between the target's normal and the line of sight, uniform
  double sigma_min_px = 0.1;    ///< corner noise per marker, sigma uniform in [min, max] (px, per axis)
  double sigma_max_px = 0.3;
};

/// `count` problems of the target `map` (every marker seen, all corners inside the image), deterministic
/// by `seed`. The noise sigma is drawn per marker, so markers differ in how far their corners can be
/// trusted, as with real detections; each detection carries its own sigma.
std::vector<PoseProblem> makePoseProblems(const CameraModel& camera, const MarkerMap& map,
                                          const PoseProblemSpec& spec, int count, std::uint64_t seed);

}  // namespace fidpose::tools
