// SPDX-License-Identifier: Apache-2.0
#pragma once

// How the 8-bit grey (Y) plane is taken out of a libcamera stream, by pixel format, and how the stream's
// format is chosen and checked. Pure functions of fourcc codes and sizes (no libcamera types), so the
// rules are tested without a camera.

#include <cstdint>
#include <span>
#include <string_view>

#include "core/status.hpp"

namespace fidpose::platform {

/// How the grey plane sits in a buffer's first plane.
enum class GreyLayout : std::uint8_t {
  kRefused,     ///< no usable grey plane: the format is refused
  kPlane,       ///< the first plane is the grey (R8) or Y (YUV420, NV12, NV21) plane: used in place
  kPackedEven,  ///< packed 4:2:2 with Y at even bytes (YUYV, YVYU): Y extracted into a separate plane
  kPackedOdd,   ///< packed 4:2:2 with Y at odd bytes (UYVY, VYUY): Y extracted into a separate plane
};

/// A pixel format the capture knows: its fourcc (as libcamera's PixelFormat::fourcc()), its name in
/// LibcameraConfig::pixel_format and its layout.
struct GreyFormat {
  std::uint32_t fourcc = 0;
  const char* name = "";
  GreyLayout layout = GreyLayout::kRefused;
};

/// The little-endian fourcc of four characters (libcamera's and V4L2's convention).
constexpr std::uint32_t fourccCode(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24);
}

/// The known formats in the order of preference when none is requested: R8, NV12, YUV420, NV21, YUYV,
/// UYVY, YVYU, VYUY (in-place grey first, then the packed ones that need a copy).
std::span<const GreyFormat> greyFormats();

/// The layout of `fourcc` (kRefused for any other format, e.g. RGB or Bayer).
GreyFormat greyFormatOf(std::uint32_t fourcc);

/// The four characters of `fourcc` into `out` ("YUYV"), NUL-terminated; `out` must hold 5 bytes.
void fourccName(std::uint32_t fourcc, char out[5]);

/// Picks the stream format among the camera's `offered` fourccs: the named one (`requested` one of
/// greyFormats()' names) or, when `requested` is empty, the first of greyFormats() offered.
/// kInvalidArgument for an unknown name, kUnavailable when the requested format (or, for "", every known
/// one) is not offered; the detail names the problem.
Status chooseGreyFormat(std::span<const std::uint32_t> offered, std::string_view requested,
                        GreyFormat* chosen);

/// Checks what the camera negotiated: the format has a grey layout, width and height positive, the
/// stride holds a row (width bytes, 2 width for packed 4:2:2) and the first plane (`plane_bytes`) holds
/// stride x height bytes. kRefused with the reason otherwise.
Status checkNegotiatedStream(std::uint32_t fourcc, int width, int height, int stride,
                             std::size_t plane_bytes);

/// Copies the Y samples of a packed 4:2:2 image (`layout` kPackedEven or kPackedOdd, rows of `stride`
/// bytes) into the grey plane `y` (rows of `width` bytes).
void extractPackedY(const std::uint8_t* packed, int width, int height, int stride, GreyLayout layout,
                    std::uint8_t* y);

}  // namespace fidpose::platform
