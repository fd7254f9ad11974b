// SPDX-License-Identifier: Apache-2.0
// The fake device's frames: capture into the oldest queued buffer, and the known pattern per format.
#include "fake_v4l2_device.hpp"

#include <algorithm>
#include <cstring>

namespace fidpose::test {

std::uint8_t FakeV4l2Device::patternValue(int x, int y, std::uint32_t sequence) {
  return static_cast<std::uint8_t>((x + 3 * y + 7 * static_cast<int>(sequence % 256)) & 0xFF);
}

void FakeV4l2Device::captureFrame() {
  const int index = queued_.front();
  queued_.erase(queued_.begin());
  Buffer& b = buffers_[static_cast<std::size_t>(index)];
  const std::uint32_t fps = time_per_frame_.denominator / std::max(time_per_frame_.numerator, 1u);
  clock_ns_ += 1000000000LL / std::max(fps, 1u);
  b.queued = false;
  b.done = true;
  b.sequence = sequence_++;
  b.timestamp_ns = clock_ns_;
  b.flags =
      (spec_.monotonic_timestamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN) |
      V4L2_BUF_FLAG_TSTAMP_SRC_EOF | V4L2_BUF_FLAG_DONE;
  fillFrame(b, b.sequence);
  b.bytesused = format_.sizeimage;
  if (short_next_) {
    b.bytesused /= 2;
    short_next_ = false;
  }
  if (corrupt_next_) {
    b.flags |= V4L2_BUF_FLAG_ERROR;
    corrupt_next_ = false;
  }
  done_.push_back(index);
}

void FakeV4l2Device::fillFrame(Buffer& buffer, std::uint32_t sequence) const {
  std::memset(buffer.memory, kPadding, buffer.length);
  const int width = static_cast<int>(format_.width);
  const int height = static_cast<int>(format_.height);
  const std::size_t bpl = format_.bytesperline;
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = buffer.memory + static_cast<std::size_t>(y) * bpl;
    for (int x = 0; x < width; ++x) {
      const std::uint8_t v = patternValue(x, y, sequence);
      switch (format_.pixelformat) {
        case V4L2_PIX_FMT_Y16: {  // the low byte carries detail below 8 bits
          const unsigned sample = (static_cast<unsigned>(v) << 8) | ((x * 13 + y) & 0xFF);
          row[2 * x] = static_cast<std::uint8_t>(sample & 0xFF);
          row[2 * x + 1] = static_cast<std::uint8_t>(sample >> 8);
          break;
        }
        case V4L2_PIX_FMT_Y10: {
          const unsigned sample = (static_cast<unsigned>(v) << 2) | ((x + y) & 3);
          row[2 * x] = static_cast<std::uint8_t>(sample & 0xFF);
          row[2 * x + 1] = static_cast<std::uint8_t>(sample >> 8);
          break;
        }
        case V4L2_PIX_FMT_YUYV:
          row[2 * x] = v;
          row[2 * x + 1] = (x & 1) != 0 ? 0x5A : 0xA5;  // V, U: not grey values of the pattern's kind
          break;
        default: row[x] = v; break;  // GREY, and NV12's Y plane
      }
    }
  }
  if (format_.pixelformat == V4L2_PIX_FMT_NV12) {
    const std::size_t chroma_rows = (static_cast<std::size_t>(height) + 1) / 2;
    for (std::size_t r = 0; r < chroma_rows; ++r) {
      std::memset(buffer.memory + (static_cast<std::size_t>(height) + r) * bpl, 0x80,
                  static_cast<std::size_t>(width));
    }
  }
}

}  // namespace fidpose::test
