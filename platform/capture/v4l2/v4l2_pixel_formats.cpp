// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_pixel_formats.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <array>
#include <cstring>

namespace fidpose::platform {
namespace {

constexpr std::array<V4l2FormatInfo, 5> kFormats{{
    {V4l2PixelFormat::kGrey, V4L2_PIX_FMT_GREY, "GREY", 1, true, 0},
    {V4l2PixelFormat::kY16, V4L2_PIX_FMT_Y16, "Y16", 2, false, 0},
    {V4l2PixelFormat::kY10, V4L2_PIX_FMT_Y10, "Y10", 2, false, 0},
    {V4l2PixelFormat::kYuyv, V4L2_PIX_FMT_YUYV, "YUYV", 2, false, 0},
    {V4l2PixelFormat::kNv12, V4L2_PIX_FMT_NV12, "NV12", 1, true, 1},
}};

}  // namespace

const V4l2FormatInfo* v4l2FormatByName(std::string_view name) {
  for (const V4l2FormatInfo& info : kFormats) {
    if (name == info.name) {
      return &info;
    }
  }
  return nullptr;
}

const V4l2FormatInfo* v4l2FormatByFourcc(std::uint32_t fourcc) {
  for (const V4l2FormatInfo& info : kFormats) {
    if (fourcc == info.fourcc) {
      return &info;
    }
  }
  return nullptr;
}

void v4l2FourccText(std::uint32_t fourcc, char out[5]) {
  for (int k = 0; k < 4; ++k) {
    const auto c = static_cast<char>((fourcc >> (8 * k)) & 0xFFu);
    out[k] = (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  out[4] = '\0';
}

std::size_t v4l2MinBytesPerLine(const V4l2FormatInfo& info, int width) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(info.bytes_per_pixel);
}

std::size_t v4l2FrameBytes(const V4l2FormatInfo& info, std::size_t bytes_per_line, int height) {
  const auto rows = static_cast<std::size_t>(height);
  const std::size_t extra_rows = info.chroma_rows_per_2_rows > 0 ? (rows + 1) / 2 : 0;
  return bytes_per_line * (rows + extra_rows);
}

void convertToGrey(const V4l2FormatInfo& info, const std::uint8_t* src, std::size_t src_stride,
                   const ImageViewMut& dst) {
  const auto width = static_cast<std::size_t>(dst.width);
  for (int y = 0; y < dst.height; ++y) {
    const std::uint8_t* in = src + static_cast<std::size_t>(y) * src_stride;
    std::uint8_t* out = dst.row(y);
    switch (info.format) {
      case V4l2PixelFormat::kGrey:
      case V4l2PixelFormat::kNv12: std::memcpy(out, in, width); break;
      case V4l2PixelFormat::kYuyv:
        for (std::size_t x = 0; x < width; ++x) out[x] = in[2 * x];
        break;
      case V4l2PixelFormat::kY16:
        // Little endian: the high byte of each sample is its top 8 bits.
        for (std::size_t x = 0; x < width; ++x) out[x] = in[2 * x + 1];
        break;
      case V4l2PixelFormat::kY10:
        for (std::size_t x = 0; x < width; ++x) {
          const unsigned value = (static_cast<unsigned>(in[2 * x + 1]) << 8) | in[2 * x];
          out[x] = static_cast<std::uint8_t>(std::min(value >> 2, 255u));
        }
        break;
    }
  }
}

}  // namespace fidpose::platform
