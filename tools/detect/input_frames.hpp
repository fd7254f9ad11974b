// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace fidpose::tools {

/// One image to detect in: a decoded image file, or one frame of a video.
struct InputFrame {
  std::string path;          ///< the file, as given on the command line (or folder + file name)
  std::optional<int> frame;  ///< frame index (0-based) for a video; empty for an image file
  cv::Mat image;             ///< as decoded (grey or colour)
  /// What was wrong with the file without stopping its decoding (truncated, damaged), each naming it.
  std::vector<std::string> warnings;
  /// Significant bits the file states for its samples (PNG sBIT); 0 when it does not say.
  int significant_bits = 0;
};

/// Called for each decoded frame, in input order.
using FrameHandler = std::function<void(const InputFrame&)>;
/// Called once per input that cannot be read, with a one-line message naming the file and the problem.
using InputErrorHandler = std::function<void(const std::string&)>;

/// Walks the command line's inputs in order: an image file gives one frame; a folder gives the entries
/// with an image extension directly inside it, sorted by name (other files are skipped; a folder, FIFO,
/// device or symlink loop named like an image is reported); a video file gives its frames. Only regular
/// files are opened, and an image's header is read before it is decoded (loadImage: an image larger than
/// `max_width` x `max_height` is refused undecoded).
/// A file whose extension is neither an image's nor a video's is read as an image when OpenCV recognises
/// its content, and reported as unsupported otherwise. Each bad input is reported through `on_error`
/// and the walk continues with the next one. Returns the number of inputs reported as errors.
int forEachInputFrame(const std::vector<std::string>& inputs, int max_width, int max_height,
                      const FrameHandler& on_frame, const InputErrorHandler& on_error);

/// File name of the overlay written for a frame: the input's stem + ".png", with "_f<frame>" (six
/// digits) before the extension for a video frame.
std::string overlayFileName(const InputFrame& frame);

}  // namespace fidpose::tools
