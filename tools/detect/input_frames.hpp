// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <set>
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

/// Names the overlays of one run, each unique: the frame's path as given (folder input + file name),
/// lexically normalised, without its root, "." and ".." components, + ".png" (a/x.jpg -> a/x.jpg.png,
/// /data/b/x.png -> data/b/x.png.png), with "_f<frame>" (six digits) before ".png" for a video frame.
/// A byte that cannot be in a file name (not printable UTF-8, '\') becomes '_', a leading dot '_',
/// and a long component is shortened, so that every name passes OutputDir's rule. A name already given
/// in the run gets "~2", "~3", ... before ".png": no overlay of the run replaces another.
class OverlayNamer {
 public:
  std::string nameFor(const InputFrame& frame);

 private:
  std::set<std::string> used_;
};

}  // namespace fidpose::tools
