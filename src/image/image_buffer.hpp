// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>

#include "image/image_view.hpp"

namespace fidpose {

/// An owning 8-bit grey image with rows padded to a multiple of 64 bytes. Allocated once (constructor or
/// `allocate`); views of it are handed to the frame path.
class ImageBuffer {
 public:
  ImageBuffer() = default;
  ImageBuffer(int width, int height) { allocate(width, height); }

  /// (Re)allocates for `width` x `height` pixels, zero-filled. Init-time only.
  void allocate(int width, int height);

  [[nodiscard]] ImageViewMut mut() { return {data_.get(), width_, height_, stride_}; }
  [[nodiscard]] ImageView view() const { return {data_.get(), width_, height_, stride_}; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::ptrdiff_t stride() const { return stride_; }

 private:
  std::unique_ptr<std::uint8_t[]> data_;
  int width_ = 0;
  int height_ = 0;
  std::ptrdiff_t stride_ = 0;
};

}  // namespace fidpose
