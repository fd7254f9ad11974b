// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/image_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/common/cli/quiet_stderr.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

constexpr std::array<std::string_view, 14> kImageExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                               ".tiff", ".pgm", ".ppm",  ".pbm", ".pnm",
                                                               ".webp", ".jp2", ".sr",   ".ras"};
constexpr std::array<std::string_view, 10> kVideoExtensions = {".mp4", ".avi",  ".mkv", ".mov", ".webm",
                                                               ".mpg", ".mpeg", ".m4v", ".wmv", ".ogv"};

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, const std::string& ext) {
  return std::find(list.begin(), list.end(), ext) != list.end();
}

}  // namespace

bool hasImageExtension(const std::filesystem::path& path) {
  return contains(kImageExtensions, lowerExtension(path));
}

bool hasVideoExtension(const std::filesystem::path& path) {
  return contains(kVideoExtensions, lowerExtension(path));
}

std::vector<std::filesystem::path> listImages(const std::filesystem::path& folder) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && hasImageExtension(it->path())) files.push_back(it->path());
  }
  if (ec) throw ToolError(folder.string() + ": cannot list folder (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  return files;
}

cv::Mat readImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ToolError(path.string() + ": no such file or folder");
  if (!std::filesystem::is_regular_file(path, ec)) throw ToolError(path.string() + ": not a regular file");
  cv::Mat image;
  try {
    const QuietStderr quiet;
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ToolError(path.string() + ": cannot decode image (" + e.msg + ")");
  }
  if (image.empty()) {
    throw ToolError(path.string() +
                    ": cannot decode image (corrupt, truncated or not in a format OpenCV reads)");
  }
  return image;
}

cv::Mat toGrey(const cv::Mat& image) {
  cv::Mat eight_bit = image;
  if (image.depth() == CV_16U) {
    image.convertTo(eight_bit, CV_MAKETYPE(CV_8U, image.channels()), 1.0 / 257.0);
  } else if (image.depth() == CV_32F || image.depth() == CV_64F) {
    image.convertTo(eight_bit, CV_MAKETYPE(CV_8U, image.channels()), 255.0);
  } else if (image.depth() != CV_8U) {
    throw ToolError("unsupported pixel depth " + std::to_string(image.depth()));
  }
  cv::Mat grey;
  switch (eight_bit.channels()) {
    case 1: grey = eight_bit; break;
    case 3: cv::cvtColor(eight_bit, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(eight_bit, grey, cv::COLOR_BGRA2GRAY); break;
    default: throw ToolError("unsupported channel count " + std::to_string(eight_bit.channels()));
  }
  return grey;
}

cv::Mat toBgr(const cv::Mat& image) {
  cv::Mat eight_bit = image.depth() == CV_8U ? image : toGrey(image);
  cv::Mat bgr;
  switch (eight_bit.channels()) {
    case 1: cv::cvtColor(eight_bit, bgr, cv::COLOR_GRAY2BGR); break;
    case 4: cv::cvtColor(eight_bit, bgr, cv::COLOR_BGRA2BGR); break;
    default: bgr = eight_bit.clone();
  }
  return bgr;
}

ImageView viewOf(const cv::Mat& grey) {
  return {grey.ptr<std::uint8_t>(0), grey.cols, grey.rows, static_cast<std::ptrdiff_t>(grey.step[0])};
}

void writeImage(const std::filesystem::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw ToolError(path.string() + ": cannot write image (" + e.msg + ")");
  }
  if (!ok) throw ToolError(path.string() + ": cannot write image");
}

}  // namespace fidpose::tools
