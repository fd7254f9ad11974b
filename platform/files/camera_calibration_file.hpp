// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "camera/calibration_text.hpp"

namespace fidpose::platform {

/// Reads the calibration file `path` (OpenCV FileStorage YAML or ROS camera_info YAML, see
/// camera/calibration_text.hpp for what is accepted) into `out`. False, with `out` unchanged and `error` set
/// to one line naming the file, the line and the field ("'cam.yml' line 9: camera_matrix.data: 8 numbers,
/// but rows x cols = 3 x 3 = 9"), when the file cannot be read or is not a valid calibration.
/// `options` supplies the image size for files without one. Init-time use (allocates).
bool loadCameraCalibration(const std::string& path, CameraCalibration* out, std::string* error,
                           const CalibrationOptions& options = {});

}  // namespace fidpose::platform
