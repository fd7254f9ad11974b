// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "image/image_view.hpp"

namespace fidpose::tools {

/// Whether `path`'s extension names an image format the tools read (png, jpg, bmp, tiff, pgm, ...).
bool hasImageExtension(const std::filesystem::path& path);
/// Whether `path`'s extension names a video container the tools read (mp4, avi, mkv, mov, ...).
bool hasVideoExtension(const std::filesystem::path& path);

/// The image files directly inside `folder` (by extension), sorted by name. Throws ToolError when the
/// folder cannot be listed.
std::vector<std::filesystem::path> listImages(const std::filesystem::path& folder);

/// Decodes an image file as it is stored (grey or colour). Throws ToolError naming the file and the
/// problem (missing, not decodable).
cv::Mat readImage(const std::filesystem::path& path);

/// An 8-bit single-channel copy-free or converted version of `image` (colour and alpha converted with
/// OpenCV's luminance weights, 16-bit scaled down). Throws ToolError for depths it cannot convert.
cv::Mat toGrey(const cv::Mat& image);

/// A BGR 8-bit version of `image`, for drawing overlays.
cv::Mat toBgr(const cv::Mat& image);

/// A non-owning view of an 8-bit single-channel matrix (rows may be padded).
ImageView viewOf(const cv::Mat& grey);

/// Writes `image` to `path`; throws ToolError naming the file when it cannot be written.
void writeImage(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace fidpose::tools
