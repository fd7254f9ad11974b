// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>

namespace fidpose {

/// A non-owning view of an 8-bit grey image: `height` rows of `width` pixels, row r starting at
/// `data + r * stride` (stride in bytes, >= width). Wraps a driver's or a caller's buffer without a copy.
/// Pixel (x, y) has its centre at coordinate (x, y) (OpenCV's convention).
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;

  [[nodiscard]] bool valid() const { return data != nullptr && width > 0 && height > 0 && stride >= width; }
  [[nodiscard]] const std::uint8_t* row(int y) const { return data + y * stride; }
  [[nodiscard]] std::uint8_t at(int x, int y) const { return data[y * stride + x]; }
};

/// A non-owning, writable view of an 8-bit grey image (see ImageView).
struct ImageViewMut {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;

  [[nodiscard]] bool valid() const { return data != nullptr && width > 0 && height > 0 && stride >= width; }
  [[nodiscard]] std::uint8_t* row(int y) const { return data + y * stride; }
  [[nodiscard]] std::uint8_t& at(int x, int y) const { return data[y * stride + x]; }
  [[nodiscard]] ImageView view() const { return {data, width, height, stride}; }
  operator ImageView() const { return view(); }  // NOLINT: a writable view is also a readable one
};

}  // namespace fidpose
