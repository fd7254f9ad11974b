// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "detect/detection.hpp"
#include "tools/common/pipeline/pose_stage.hpp"
#include "tools/detect/input_frames.hpp"

namespace fidpose::tools {

/// Decimal digits written after the point: corners and sigmas to 1e-5 px, margins to 1e-4, times to 1 us.
inline constexpr int kCornerDecimals = 5;
inline constexpr int kSigmaDecimals = 5;
inline constexpr int kMarginDecimals = 4;
inline constexpr int kTimeDecimals = 3;

/// What the run says about one frame beyond its markers: its warnings and, for a 16-bit image, the
/// significant bits its samples were scaled from and where that count came from.
struct FrameNotes {
  std::vector<std::string> warnings;  ///< each one line naming the file
  int significant_bits = 0;           ///< 0 for an 8-bit image
  const char* bits_source = "";       ///< "--bits", "png sBIT" or "image maximum"
};

/// The JSON line of one frame (no trailing newline):
/// {"image": PATH, ["image_percent": ESCAPED,] ["frame": k,] "width": W, "height": H,
///  ["significant_bits": B, "significant_bits_source": S,] "time_ms": T, "markers": [{"id": N,
///  "dictionary": NAME, "corners": [[x,y] x4], "corner_sigma_px": [s x4], "margin": M}, ...]}
/// Corners in OpenCV's order and pixel convention; dot markers have "dictionary": "DOTS" and id = dot count.
/// With `poses` (one report per marker, from --camera): each marker with a known side gains "pose" (T_C_M,
/// pose_report.hpp), with a map each marker gains "in_map" and the line "target" (T_C_T) after
/// "markers"; "pose_time_ms" is the wall time of all pose estimates of the image. A PATH that is not
/// valid UTF-8 is written with U+FFFD for its stray bytes and, in "image_percent", percent-encoded
/// (percentEncoded: the exact bytes). With `notes`, "warnings": [TEXT, ...] ends the line when there are
/// any.
std::string detectionJsonLine(const InputFrame& frame, const std::vector<MarkerDetection>& markers,
                              double time_ms, const FramePoses* poses = nullptr, double pose_time_ms = 0.0,
                              const FrameNotes* notes = nullptr);

/// A human-readable block for one frame: a header line (path, size, marker count, time) and one
/// indented line per marker (type, id, corners, mean corner sigma, margin); with `poses`, a pose line
/// under each marker that has one and the target pose after the header.
std::string detectionSummary(const InputFrame& frame, const std::vector<MarkerDetection>& markers,
                             double time_ms, const FramePoses* poses = nullptr);

}  // namespace fidpose::tools
