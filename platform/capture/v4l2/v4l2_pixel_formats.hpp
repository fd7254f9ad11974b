// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "image/image_view.hpp"

namespace fidpose::platform {

/// The V4L2 pixel formats the capture source reads. All are single-planar (one buffer per frame).
enum class V4l2PixelFormat : std::uint8_t {
  kGrey = 0,  ///< 8-bit grey; handed out in place
  kY16 = 1,   ///< 16-bit grey, little endian; converted to 8 bits (value >> 8)
  kY10 = 2,   ///< 10-bit grey in the low bits of 16-bit little-endian words; converted (value >> 2)
  kYuyv = 3,  ///< packed 4:2:2 Y0 U Y1 V; the Y samples are copied out
  kNv12 = 4,  ///< 4:2:0, a Y plane followed by interleaved CbCr; the Y plane is handed out in place
};

/// What the source needs to know of one pixel format.
struct V4l2FormatInfo {
  V4l2PixelFormat format;      ///< which one
  std::uint32_t fourcc;        ///< V4L2_PIX_FMT_*
  const char* name;            ///< as V4l2Config::pixel_format spells it ("GREY", "Y16", ...)
  int bytes_per_pixel;         ///< bytes of one pixel in the (first) plane's rows
  bool y_plane_in_place;       ///< the 8-bit Y plane is the buffer itself (no conversion)
  int chroma_rows_per_2_rows;  ///< extra rows of the same stride per two image rows (NV12: 1)
};

/// Looks a format up by its config name ("GREY", "Y16", "Y10", "YUYV", "NV12"); null when unknown.
const V4l2FormatInfo* v4l2FormatByName(std::string_view name);
/// Looks a format up by its V4L2 fourcc; null when the source cannot read it.
const V4l2FormatInfo* v4l2FormatByFourcc(std::uint32_t fourcc);
/// Writes the four characters of a fourcc and a terminating zero into `out`, e.g. "YUYV".
void v4l2FourccText(std::uint32_t fourcc, char out[5]);

/// Bytes of one row of `width` pixels without padding (the smallest valid bytesperline).
std::size_t v4l2MinBytesPerLine(const V4l2FormatInfo& info, int width);
/// Bytes of one whole frame of `height` rows at `bytes_per_line` (NV12 includes its CbCr rows).
std::size_t v4l2FrameBytes(const V4l2FormatInfo& info, std::size_t bytes_per_line, int height);

/// Writes the 8-bit grey (Y) plane of one frame in a converted format (Y16, Y10, YUYV) into `dst`
/// (`dst.width` x `dst.height` pixels). `src` holds the frame's rows at `src_stride` bytes each. Y16 keeps
/// the high byte, Y10 drops its two low bits (values above 10 bits saturate at 255). For GREY and NV12 it
/// copies the Y plane (the source hands those out in place and does not call it). Never allocates.
void convertToGrey(const V4l2FormatInfo& info, const std::uint8_t* src, std::size_t src_stride,
                   const ImageViewMut& dst);

}  // namespace fidpose::platform
