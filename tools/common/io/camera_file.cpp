// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/camera_file.hpp"

#include "camera/distortion_check.hpp"
#include "platform/files/camera_calibration_file.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

/// The reader's message for a file that has no image size while none was supplied (calibration_text.cpp).
constexpr const char* kNoImageSize = "the file has no image size";

}  // namespace

CalibrationFile CalibrationFile::load(const std::string& path) {
  CalibrationFile file;
  file.path_ = path;
  CameraCalibration calib;
  std::string error;
  if (platform::loadCameraCalibration(path, &calib, &error)) {
    file.camera_ = calib.camera;
    file.has_image_size_ = true;
    return file;
  }
  if (error.find(kNoImageSize) == std::string::npos) throw ToolError("camera: " + error);
  // The size is the reader's last check, so everything else in the file is valid: read it again with a
  // placeholder size, replaced by each image's own in cameraFor().
  CalibrationOptions placeholder;
  placeholder.image_width = 1;
  placeholder.image_height = 1;
  if (!platform::loadCameraCalibration(path, &calib, &error, placeholder))
    throw ToolError("camera: " + error);
  file.camera_ = calib.camera;
  file.has_image_size_ = false;
  return file;
}

CameraModel CalibrationFile::cameraFor(int width, int height) const {
  CameraModel camera = camera_;
  if (!has_image_size_) {
    camera.setImageSize(width, height);
    // The file had no size, so its distortion was checked over no image: check it over this one's (once
    // per size).
    if (width != checked_width_ || height != checked_height_) {
      const DistortionInvertibility inv = checkDistortionInvertible(camera);
      if (!inv.ok) {
        throw ToolError("camera: '" + path_ + "': distortion_coefficients: " + inv.text + " for " +
                        std::to_string(width) + "x" + std::to_string(height) + " images");
      }
      checked_width_ = width;
      checked_height_ = height;
    }
    return camera;
  }
  if (camera.width() != width || camera.height() != height) {
    throw ToolError("image is " + std::to_string(width) + "x" + std::to_string(height) + " but the camera '" +
                    path_ + "' is calibrated for " + std::to_string(camera.width()) + "x" +
                    std::to_string(camera.height()));
  }
  return camera;
}

}  // namespace fidpose::tools
