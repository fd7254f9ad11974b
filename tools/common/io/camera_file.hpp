// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "camera/camera_model.hpp"

namespace fidpose::tools {

/// A camera calibration file as the host tools use it: loaded once, then matched against each image.
///
/// Calibration files that carry an image size (image_width / image_height) are only valid for images of
/// that size; files without one (OpenCV's aruco tutorial_camera_params.yml) take each image's size.
///
///     const CalibrationFile calib = CalibrationFile::load("cam.yml");  // throws ToolError
///     const CameraModel camera = calib.cameraFor(image.cols, image.rows);  // throws on a size mismatch
class CalibrationFile {
 public:
  /// Reads `path` (OpenCV FileStorage or ROS camera_info YAML). Throws ToolError with one line naming
  /// the file, the line and the field when it cannot be read or is not a valid calibration.
  static CalibrationFile load(const std::string& path);

  /// The camera for an image of `width` x `height` pixels: the file's model, with the image's size when
  /// the file has none. Throws ToolError naming both sizes when the file's size differs, or naming the file
  /// when its distortion is not invertible over such an image (checkDistortionInvertible; a file with a
  /// size was checked at load).
  [[nodiscard]] CameraModel cameraFor(int width, int height) const;

  /// Whether the file gave the image size.
  [[nodiscard]] bool hasImageSize() const { return has_image_size_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// The model as read (its size is a placeholder 1 x 1 when hasImageSize() is false).
  [[nodiscard]] const CameraModel& camera() const { return camera_; }

 private:
  std::string path_;
  CameraModel camera_;
  bool has_image_size_ = false;
  mutable int checked_width_ = 0;  ///< the image size the distortion was last checked for (no file size)
  mutable int checked_height_ = 0;
};

}  // namespace fidpose::tools
