// SPDX-License-Identifier: Apache-2.0
#include "image/image_buffer.hpp"

#include <cstring>

namespace fidpose {

void ImageBuffer::allocate(int width, int height) {
  if (width <= 0 || height <= 0) {
    data_.reset();
    width_ = height_ = 0;
    stride_ = 0;
    return;
  }
  width_ = width;
  height_ = height;
  stride_ = (static_cast<std::ptrdiff_t>(width) + 63) / 64 * 64;
  const std::size_t bytes = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height);
  data_.reset(new std::uint8_t[bytes]);
  std::memset(data_.get(), 0, bytes);
}

}  // namespace fidpose
