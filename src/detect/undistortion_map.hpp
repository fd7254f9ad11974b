// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "camera/camera_model.hpp"
#include "core/fixed_vector.hpp"
#include "core/geometry2d.hpp"
#include "core/status.hpp"

namespace fidpose {

/// The undistorted normalised coordinates (X/Z, Y/Z) of every pixel of a camera's image, tabulated once so
/// that the corner refinement can fit the sides of a marker as straight lines where they are straight.
///
/// init() allocates 8 bytes per pixel and unprojects every pixel (CameraModel::unproject); it is not meant
/// for the frame path. After it, at() is a table read and nothing allocates.
///
///     UndistortionMap map;
///     if (!map.init(camera).ok()) ...;   // allocates and fills the table
///     Point2 x;
///     if (map.at(12, 34, &x)) ...        // pixel (12, 34) -> normalised, undistorted
class UndistortionMap {
 public:
  /// Tabulates `camera` (validated here). Pixels whose ray cannot be found (the fisheye beyond 90 degrees,
  /// where a strong radial distortion folds back) are marked undefined. On failure the map is left empty.
  Status init(const CameraModel& camera);

  /// Frees the table: the map becomes inactive.
  void reset();

  /// True after a successful init().
  [[nodiscard]] bool active() const { return width_ > 0; }
  [[nodiscard]] const CameraModel& camera() const { return camera_; }
  /// Image size of the table, pixels.
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

  /// Undistorted normalised coordinates of the centre of pixel (x, y). False outside the image or where
  /// the pixel's ray is undefined.
  bool at(int x, int y, Point2* xn) const {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
    const float* v = &table_.data()[2 * (static_cast<long>(y) * width_ + x)];
    if (!(v[0] == v[0])) return false;  // NaN marks an undefined pixel
    xn->x = v[0];
    xn->y = v[1];
    return true;
  }

  /// Undistorted normalised coordinates of a sub-pixel image point (iterative: a few per marker side).
  bool undistort(Point2 px, Point2* xn) const;

  /// The pixel of normalised coordinates `xn` and d(pixel) / d(xn) (row-major 2x2). False when the point
  /// is not in front of the camera.
  bool distort(Point2 xn, Point2* px, double J[2][2]) const;

 private:
  CameraModel camera_;
  FixedVector<float> table_;  ///< (x, y) per pixel, row-major; NaN where undefined
  int width_ = 0;
  int height_ = 0;
};

}  // namespace fidpose
