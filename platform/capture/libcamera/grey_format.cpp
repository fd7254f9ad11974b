// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/libcamera/grey_format.hpp"

#include <array>
#include <cstring>

namespace fidpose::platform {
namespace {

constexpr std::array<GreyFormat, 8> kFormats{{
    {fourccCode('R', '8', ' ', ' '), "R8", GreyLayout::kPlane},
    {fourccCode('N', 'V', '1', '2'), "NV12", GreyLayout::kPlane},
    {fourccCode('Y', 'U', '1', '2'), "YUV420", GreyLayout::kPlane},
    {fourccCode('N', 'V', '2', '1'), "NV21", GreyLayout::kPlane},
    {fourccCode('Y', 'U', 'Y', 'V'), "YUYV", GreyLayout::kPackedEven},
    {fourccCode('U', 'Y', 'V', 'Y'), "UYVY", GreyLayout::kPackedOdd},
    {fourccCode('Y', 'V', 'Y', 'U'), "YVYU", GreyLayout::kPackedEven},
    {fourccCode('V', 'Y', 'U', 'Y'), "VYUY", GreyLayout::kPackedOdd},
}};

bool isOffered(std::span<const std::uint32_t> offered, std::uint32_t fourcc) {
  for (std::uint32_t f : offered)
    if (f == fourcc) return true;
  return false;
}

}  // namespace

std::span<const GreyFormat> greyFormats() { return kFormats; }

GreyFormat greyFormatOf(std::uint32_t fourcc) {
  for (const GreyFormat& f : kFormats)
    if (f.fourcc == fourcc) return f;
  return GreyFormat{fourcc, "", GreyLayout::kRefused};
}

void fourccName(std::uint32_t fourcc, char out[5]) {
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((fourcc >> (8 * i)) & 0xffu);
    out[i] = c >= 0x20 && c < 0x7f ? c : '?';
  }
  out[4] = '\0';
}

Status chooseGreyFormat(std::span<const std::uint32_t> offered, std::string_view requested,
                        GreyFormat* chosen) {
  if (requested.empty()) {
    for (const GreyFormat& f : kFormats) {
      if (isOffered(offered, f.fourcc)) {
        *chosen = f;
        return Status::success();
      }
    }
    return Status::failure(
        StatusCode::kUnavailable,
        "libcamera: the camera offers no grey or YUV format (R8, NV12, YUV420, NV21, YUYV, "
        "UYVY, YVYU, VYUY)");
  }
  for (const GreyFormat& f : kFormats) {
    if (requested != f.name) continue;
    if (!isOffered(offered, f.fourcc))
      return Status::failure(StatusCode::kUnavailable,
                             "libcamera: the requested pixel_format is not offered");
    *chosen = f;
    return Status::success();
  }
  return Status::failure(
      StatusCode::kInvalidArgument,
      "libcamera: pixel_format must be R8, YUV420, NV12, NV21, YUYV, UYVY, YVYU, VYUY or empty");
}

Status checkNegotiatedStream(std::uint32_t fourcc, int width, int height, int stride,
                             std::size_t plane_bytes) {
  const GreyFormat f = greyFormatOf(fourcc);
  if (f.layout == GreyLayout::kRefused)
    return Status::failure(StatusCode::kRefused,
                           "libcamera: the camera adjusted the stream to a format without grey");
  if (width <= 0 || height <= 0)
    return Status::failure(StatusCode::kRefused, "libcamera: negotiated size is not positive");
  const std::int64_t row = f.layout == GreyLayout::kPlane ? width : 2 * std::int64_t{width};
  if (stride < row)
    return Status::failure(StatusCode::kRefused, "libcamera: negotiated stride smaller than a row");
  if (static_cast<std::int64_t>(stride) * height > static_cast<std::int64_t>(plane_bytes))
    return Status::failure(StatusCode::kRefused,
                           "libcamera: the buffer's first plane is smaller than stride x height");
  return Status::success();
}

void extractPackedY(const std::uint8_t* packed, int width, int height, int stride, GreyLayout layout,
                    std::uint8_t* y) {
  const int first = layout == GreyLayout::kPackedOdd ? 1 : 0;
  for (int r = 0; r < height; ++r) {
    const std::uint8_t* in = packed + static_cast<std::ptrdiff_t>(r) * stride + first;
    std::uint8_t* out = y + static_cast<std::ptrdiff_t>(r) * width;
    for (int x = 0; x < width; ++x) out[x] = in[2 * x];
  }
}

}  // namespace fidpose::platform
