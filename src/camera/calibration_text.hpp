// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string_view>

#include "camera/camera_model.hpp"
#include "core/parse_error.hpp"

namespace fidpose {

/// The convention a calibration text follows (informational: both are read by the same rules).
enum class CalibrationFormat : std::uint8_t {
  kOpenCvFileStorage,  ///< `%YAML:1.0` header or `!!opencv-matrix` matrices (cv::FileStorage)
  kRosCameraInfo,      ///< ROS camera_info YAML (camera_calibration_parsers)
};

/// What the caller knows beside the file.
struct CalibrationOptions {
  /// Image size in pixels (0 = not given). Used when the file has no image_width/image_height (as
  /// OpenCV's aruco tutorial_camera_params.yml); when the file has them, they must be equal.
  int image_width = 0;
  int image_height = 0;  ///< see image_width
};

/// A camera calibration read from text.
struct CameraCalibration {
  static constexpr int kNameCapacity = 64;  ///< bytes of camera_name, terminating zero included

  CameraModel camera;  ///< valid (validate() succeeds) after a successful read
  CalibrationFormat format = CalibrationFormat::kOpenCvFileStorage;  ///< the convention detected
  char camera_name[kNameCapacity] = {};  ///< ROS `camera_name` (truncated to fit), empty when absent
};

/// Reads a camera calibration from an in-memory YAML text (no file access; see platform/files for that).
///
/// Read with the project's YAML reader (text/yaml.hpp) and field reader (text/fields.hpp). Unknown keys
/// at the top are ignored, so full cv::calibrateCamera sample output with extrinsics and image points reads:
///
///     %YAML:1.0                                   # optional; OpenCV writes it
///     image_width: 640                            # optional if `options` gives the size
///     image_height: 480
///     camera_name: narrow_stereo                  # optional (ROS)
///     camera_matrix: !!opencv-matrix              # the tag is optional (ROS has none)
///       rows: 3
///       cols: 3
///       dt: d                                     # optional: d or f
///       data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]     # flow or block sequence; no skew
///     distortion_model: plumb_bob                 # optional, see below
///     distortion_coefficients:                    # a row or column vector (rows x cols = count)
///       rows: 1
///       cols: 5
///       data: [k1, k2, p1, p2, k3]
///
/// The distortion model is taken from `distortion_model` (ROS): `plumb_bob` (4 or 5 coefficients, or none),
/// `rational_polynomial` (8), `equidistant` or `fisheye` (Kannala–Brandt k1..k4); or from `fisheye_model: 1`
/// (the flag OpenCV's camera_calibration sample writes; 0 = radial-tangential). Without either, the
/// coefficients are OpenCV's radial-tangential (0, 4, 5 or 8 of them). Checked: matrix sizes, data counts,
/// numbers (the one number rule: decimal, so `.nan` and `.inf` are refused), fx and fy positive, the last
/// row of camera_matrix 0 0 1, the image size present and positive. Errors name the field and the place
/// ("camera_matrix: fx (data[0]) = -628.2 must be positive (line 9, column 10)"); on failure `out` is
/// left unchanged.
ParseError parseCameraCalibration(std::string_view text, CameraCalibration* out,
                                  const CalibrationOptions& options = {});

}  // namespace fidpose
