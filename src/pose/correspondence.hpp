// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "core/geometry2d.hpp"

namespace fidpose {

/// One 2D-3D correspondence for pose estimation: a detected image corner and the map point it is matched
/// to. Plain data (usable in FixedVector); Eigen views through the accessors.
///
/// Groups: the corners of one marker share `group` (for instance the marker id) and are listed
/// consecutively; a run of equal `group` values is one group. For a rotation-symmetric marker (a dot
/// marker, `symmetric` set on all its corners) the four image corners are listed in their cyclic image
/// order from an arbitrary start and the 3D points in the map's corner order; the pairing is known only up
/// to a cyclic shift s: image corner k belongs to the group's 3D point (k + s) mod n. The pose stage
/// chooses s (PoseRansac).
///
///     Correspondence c;
///     c.setBearing(ray_C);              // from the camera model's unproject
///     c.pixel = corner_px;              // the detected corner, pixels
///     c.sigma_px = corner_sigma_px;     // its standard deviation per axis, pixels
///     c.setPoint(p_T);                  // the map's 3D corner, target frame, metres
///     c.group = marker_id;
struct Correspondence {
  double bearing_C[3] = {0.0, 0.0, 1.0};  ///< unit ray towards the corner, camera frame C
  Point2 pixel;                           ///< measured image position, pixels (OpenCV convention)
  double sigma_px = 1.0;                  ///< standard deviation of `pixel` per axis, pixels, > 0
  double point_T[3] = {0.0, 0.0, 0.0};    ///< the 3D point in the target frame T, metres
  std::int32_t group = 0;                 ///< marker this corner belongs to (consecutive runs)
  bool symmetric = false;                 ///< the group's vertex order is known up to a cyclic shift

  /// The bearing as an Eigen vector (camera frame, unit length).
  [[nodiscard]] Eigen::Vector3d bearing() const { return {bearing_C[0], bearing_C[1], bearing_C[2]}; }
  /// The 3D point as an Eigen vector (target frame, metres).
  [[nodiscard]] Eigen::Vector3d point() const { return {point_T[0], point_T[1], point_T[2]}; }
  /// Sets the bearing to `ray_C` normalised to unit length.
  void setBearing(const Eigen::Vector3d& ray_C) {
    const Eigen::Vector3d u = ray_C.normalized();
    bearing_C[0] = u.x(), bearing_C[1] = u.y(), bearing_C[2] = u.z();
  }
  /// Sets the bearing from a normalised (undistorted) image point (x, y) = (X/Z, Y/Z).
  void setNormalizedImagePoint(double x, double y) { setBearing({x, y, 1.0}); }
  /// Sets the 3D point (target frame, metres).
  void setPoint(const Eigen::Vector3d& p_T) {
    point_T[0] = p_T.x(), point_T[1] = p_T.y(), point_T[2] = p_T.z();
  }
};

}  // namespace fidpose
