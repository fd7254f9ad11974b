// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "camera/camera_model.hpp"
#include "core/geometry2d.hpp"

namespace fidpose {

/// A pinhole camera with OpenCV's rational radial-tangential distortion.
///
/// With (x, y) = (X/Z, Y/Z), r^2 = x^2 + y^2 and the coefficients dist = {k1, k2, p1, p2, k3, k4, k5, k6}:
///
///     radial = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
///     x' = x radial + 2 p1 x y + p2 (r^2 + 2 x^2)
///     y' = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
///     u = fx x' + cx,   v = fy y' + cy
///
/// which is what cv::projectPoints computes (OpenCV's documentation of calib3d). All-zero coefficients
/// mean no distortion; a 4- or 5-coefficient OpenCV calibration fills the first 4 or 5 and leaves the rest 0.
/// Pixels follow OpenCV's convention: the centre of pixel (0,0) is at (0,0). Points are in the camera
/// frame C (x right, y down, z forward along the optical axis), metres or any unit.
///
///     PinholeRadtan cam{1280, 960, 1000, 1000, 639.5, 479.5, {-0.1, 0.01}};
///     Point2 px;
///     if (cam.project({0.1, 0.0, 1.0}, &px)) ...
/// The renderer's camera; CameraModel is the general model (also fisheye) of the pose stages, and the two
/// convert into each other (toCameraModel, fromCameraModel) with the same distortion code underneath.
struct PinholeRadtan {
  int width = 0;                              ///< image width, pixels
  int height = 0;                             ///< image height, pixels
  double fx = 0.0, fy = 0.0;                  ///< focal lengths, pixels
  double cx = 0.0, cy = 0.0;                  ///< principal point, pixels (OpenCV convention)
  double dist[8] = {0, 0, 0, 0, 0, 0, 0, 0};  ///< k1 k2 p1 p2 k3 k4 k5 k6 (OpenCV's order); zeros = none

  /// An undistorted camera of `width` x `height` with focal length `f` (pixels), principal point at
  /// the image centre ((width-1)/2, (height-1)/2).
  static PinholeRadtan ideal(int width, int height, double f);

  /// True when every distortion coefficient is zero.
  [[nodiscard]] bool hasDistortion() const;

  /// Projects a point of the camera frame to pixels. False (and `px` untouched) when the point is not in
  /// front of the camera (z <= 0). Points outside the image are projected too.
  bool project(const Eigen::Vector3d& p_cam, Point2* px) const;

  /// Applies the distortion to normalised coordinates (x, y) = (X/Z, Y/Z): returns (x', y').
  [[nodiscard]] Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xy) const;

  /// Inverts distortNormalized by Newton iteration (at most `kMaxUndistortIterations`), stopping when the
  /// distortion of the estimate is within ~1e-14 of `xy_distorted` (normalised units). False when it did
  /// not reach 1e-12 (the result is then the last estimate), e.g. outside the model's invertible range.
  bool undistortNormalized(const Eigen::Vector2d& xy_distorted, Eigen::Vector2d* xy) const;

  /// The ray through pixel `px`: a unit vector in the camera frame, z > 0. False when the iterative
  /// undistortion did not converge (the ray is then the last estimate).
  bool unproject(Point2 px, Eigen::Vector3d* ray) const;

  /// This camera as a CameraModel (radial-tangential, 8 coefficients).
  [[nodiscard]] CameraModel toCameraModel() const;

  /// The PinholeRadtan of a radial-tangential `model` (its 0, 4 or 5 coefficients padded with zeros).
  /// False, and `out` untouched, for a fisheye model or an invalid coefficient count.
  static bool fromCameraModel(const CameraModel& model, PinholeRadtan* out);

  static constexpr int kMaxUndistortIterations = 100;
};

}  // namespace fidpose
