// SPDX-License-Identifier: Apache-2.0
#include "platform/files/camera_calibration_file.hpp"

#include "platform/files/text_file.hpp"

namespace fidpose::platform {

bool loadCameraCalibration(const std::string& path, CameraCalibration* out, std::string* error,
                           const CalibrationOptions& options) {
  std::string text;
  if (!readTextFile(path, &text, error)) return false;
  const ParseError e = parseCameraCalibration(text, out, options);
  if (!e.ok()) {
    *error = "'" + path + "': " + e.message;
    return false;
  }
  return true;
}

}  // namespace fidpose::platform
