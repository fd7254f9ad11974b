// SPDX-License-Identifier: Apache-2.0
#include "tools/detect/input_frames.hpp"

#include <unistd.h>

#include <cstdio>
#include <string_view>
#include <system_error>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "platform/files/regular_file.hpp"
#include "text/file_name.hpp"
#include "text/utf8.hpp"
#include "tools/common/cli/quiet_stderr.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/image_io.hpp"

namespace fidpose::tools {

namespace {

namespace fs = std::filesystem;

struct Limits {
  int max_width;
  int max_height;
};

void readImageFile(const fs::path& path, const Limits& limits, const FrameHandler& on_frame) {
  LoadedImage loaded = loadImage(path, limits.max_width, limits.max_height);
  InputFrame frame;
  frame.path = path.string();
  frame.image = std::move(loaded.image);
  frame.warnings = std::move(loaded.warnings);
  frame.significant_bits = loaded.header.significant_bits;
  on_frame(frame);
}

void readVideoFile(const fs::path& path, const FrameHandler& on_frame) {
  cv::VideoCapture capture;
  try {
    const QuietStderr quiet;
    capture.open(path.string(), cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    throw ToolError(path.string() + ": cannot open video (" + e.msg + ")");
  }
  if (!capture.isOpened()) {
    throw ToolError(path.string() + ": cannot open video (corrupt, or no decoder for its format)");
  }
  InputFrame frame;
  frame.path = path.string();
  int index = 0;
  while (true) {
    cv::Mat image;
    bool got = false;
    {
      const QuietStderr quiet;
      got = capture.read(image) && !image.empty();
    }
    if (!got) break;
    frame.frame = index++;
    frame.image = image;
    on_frame(frame);
  }
  if (index == 0) throw ToolError(path.string() + ": video has no decodable frame");
}

bool looksLikeImage(const fs::path& path) {
  try {
    return cv::haveImageReader(path.string());
  } catch (const cv::Exception&) {
    return false;
  }
}

// Reads one command-line input; returns the number of errors reported for files inside a folder.
int readInput(const std::string& input, const Limits& limits, const FrameHandler& on_frame,
              const InputErrorHandler& on_error) {
  const fs::path path(input);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::is_directory(status)) {
    // Anything but a folder must be a regular file; openRegularFile names the real cause otherwise (no
    // such file, permission, a symlink loop, a FIFO, a device), as every reader of the tools does.
    std::string why;
    const int fd = platform::openRegularFile(input, nullptr, &why);
    if (fd < 0) throw ToolError(why);
    ::close(fd);
  }
  if (fs::is_directory(status)) {
    const std::vector<fs::path> images = listImages(path);
    if (images.empty()) throw ToolError(input + ": folder contains no image files");
    // A bad file inside a folder is reported on its own; the folder's other images are still processed.
    int errors = 0;
    for (const fs::path& image : images) {
      try {
        readImageFile(image, limits, on_frame);
      } catch (const ToolError& e) {
        on_error(e.what());
        ++errors;
      }
    }
    return errors;
  }
  if (hasImageExtension(path)) {
    readImageFile(path, limits, on_frame);
  } else if (hasVideoExtension(path)) {
    readVideoFile(path, on_frame);
  } else if (looksLikeImage(path)) {
    readImageFile(path, limits, on_frame);
  } else {
    throw ToolError(input + ": unsupported input type '" + path.extension().string() +
                    "' (expected an image, a folder of images or a video)");
  }
  return 0;
}

}  // namespace

int forEachInputFrame(const std::vector<std::string>& inputs, int max_width, int max_height,
                      const FrameHandler& on_frame, const InputErrorHandler& on_error) {
  const Limits limits{max_width, max_height};
  int errors = 0;
  for (const std::string& input : inputs) {
    try {
      errors += readInput(input, limits, on_frame, on_error);
    } catch (const ToolError& e) {
      on_error(e.what());
      ++errors;
    }
  }
  return errors;
}

namespace {

/// Room left in a component for "_f000000", "~NN" and ".png".
constexpr std::size_t kOverlaySuffixRoom = 24;

/// `component` as one plain file name: bytes that are not printable UTF-8 (or are '\') become '_', a
/// leading dot '_', and it is cut (at a character boundary) to leave room for the suffixes.
std::string safeComponent(std::string_view component) {
  std::string out;
  std::size_t i = 0;
  while (i < component.size()) {
    const auto lead = static_cast<unsigned char>(component[i]);
    const std::size_t length = lead < 0x80 ? 1 : lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
    const std::string_view ch = component.substr(i, length);
    if (ch.size() == length && printableUtf8(ch) && ch != "\\" && ch != "/") {
      out += ch;
      i += length;
    } else {
      out += '_';
      ++i;
    }
  }
  if (out.empty()) out.push_back('_');
  if (out[0] == '.') out[0] = '_';
  return std::string(utf8Prefix(out, kMaxFileNameBytes - kOverlaySuffixRoom));
}

}  // namespace

std::string OverlayNamer::nameFor(const InputFrame& frame) {
  std::string base;
  for (const fs::path& part : fs::path(frame.path).lexically_normal().relative_path()) {
    const std::string text = part.string();
    if (text.empty() || text == "." || text == "..") continue;
    if (!base.empty()) base += '/';
    base += safeComponent(text);
  }
  if (base.empty()) base.push_back('_');
  if (frame.frame) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_f%06d", *frame.frame);
    base += suffix;
  }
  std::string name = base + ".png";
  for (int n = 2; used_.count(name) != 0; ++n) name = base + "~" + std::to_string(n) + ".png";
  used_.insert(name);
  return name;
}

}  // namespace fidpose::tools
