// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "image/image_view.hpp"

namespace fidpose::tools {

/// Whether `path`'s extension names an image format the tools read (png, jpg, bmp, tiff, pgm, ...).
bool hasImageExtension(const std::filesystem::path& path);
/// Whether `path`'s extension names a video container the tools read (mp4, avi, mkv, mov, ...).
bool hasVideoExtension(const std::filesystem::path& path);

/// The entries directly inside `folder` whose name has an image extension, sorted by name, whatever they
/// are (a folder, FIFO or dangling link named like an image is listed, so that reading it names the
/// problem rather than skipping it silently). Throws ToolError when the folder cannot be listed.
std::vector<std::filesystem::path> listImages(const std::filesystem::path& folder);

/// What an image file's header and structure say, read without decoding its pixels.
struct ImageHeader {
  const char* format = "";  ///< "PNG", "JPEG", "BMP", "PNM", "TIFF"; empty for a format not parsed here
  int width = 0;            ///< pixels; 0 when not known before decoding
  int height = 0;
  /// The largest significant-bit count of PNG's sBIT chunk (a 16-bit PNG holding 12-bit data says 12);
  /// 0 when the file does not say.
  int significant_bits = 0;
  /// Why the file is not whole, e.g. "truncated: no IEND chunk" (PNG), "truncated: no end-of-image
  /// marker" (JPEG), "damaged: CRC mismatch in chunk IDAT"; empty when its structure is whole.
  std::string damage;

  [[nodiscard]] bool knownSize() const { return width > 0 && height > 0; }
};

/// Parses the header of PNG (IHDR, sBIT, the chunk list to IEND with each chunk's CRC), JPEG (SOFn, the
/// segments and scans to EOI), BMP, PNM and TIFF (the first IFD's size) from the file's bytes. Any other
/// content gives an empty format and no size.
ImageHeader readImageHeader(std::string_view bytes);

/// Largest image file read, bytes (an image within the detector's 16384 x 16384 limit, stored as 16-bit
/// RGBA without compression, is 2 GiB; a camera's files are far smaller).
inline constexpr std::size_t kMaxImageFileBytes = std::size_t{1} << 30;

/// The whole content of an image file. Only a regular file is opened (platform::openRegularFile: a FIFO
/// is refused at once); throws ToolError naming the path and the real cause: no such file, permission
/// denied, a symlink loop, a folder, a FIFO or device, or a file over kMaxImageFileBytes.
std::string readImageBytes(const std::filesystem::path& path);

/// A decoded image file with its header and what was wrong with it but did not stop the decoding.
struct LoadedImage {
  cv::Mat image;                      ///< as stored (grey or colour, 8 or 16 bits)
  ImageHeader header;                 ///< format, size, sBIT, damage
  std::vector<std::string> warnings;  ///< e.g. a truncated JPEG decoded as far as its data goes
};

/// Reads and decodes an image file. The header is read first: an image larger than `max_width` x
/// `max_height` is refused before decoding ("image too large: W x H, limit MW x MH"); formats without
/// a header parser here are checked after decoding. A truncated or damaged file that still decodes gives
/// the image (decoded as far as the decoder goes) and a warning; one that does not decode is an error
/// with the damage as its reason. Throws ToolError naming the file and the problem.
LoadedImage loadImage(const std::filesystem::path& path, int max_width, int max_height);

/// Decodes an image file as it is stored (grey or colour), within the detector's largest image
/// (loadImage, warnings dropped). Throws ToolError naming the file and the problem.
cv::Mat readImage(const std::filesystem::path& path);

/// An 8-bit single-channel copy-free or converted version of `image` (colour and alpha converted with
/// OpenCV's luminance weights, 16-bit scaled down by 1/257). Throws ToolError for depths it cannot
/// convert.
cv::Mat toGrey(const cv::Mat& image);

/// As toGrey, a 16-bit image scaled from `significant_bits` (1..16) bits to 8: values 0..2^bits-1 map
/// to 0..255, larger values saturate. 8-bit and float images are converted as by toGrey.
cv::Mat toGrey(const cv::Mat& image, int significant_bits);

/// The fewest bits (8..16) that hold the largest value of a 16-bit image (a maximum of 4000 gives 12),
/// for data whose significant bits the file does not state.
int significantBitsFromMaximum(const cv::Mat& image);

/// A BGR 8-bit version of `image`, for drawing overlays.
cv::Mat toBgr(const cv::Mat& image);

/// A non-owning view of an 8-bit single-channel matrix (rows may be padded).
ImageView viewOf(const cv::Mat& grey);

/// Writes `image` to `path`; throws ToolError naming the file when it cannot be written.
void writeImage(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace fidpose::tools
