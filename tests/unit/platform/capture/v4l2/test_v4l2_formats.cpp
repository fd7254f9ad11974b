// SPDX-License-Identifier: Apache-2.0
// The pixel-format table and the conversions to an 8-bit grey plane.
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <cstdint>
#include <string>
#include <vector>

#include "platform/capture/v4l2/v4l2_pixel_formats.hpp"

using namespace fidpose;
using namespace fidpose::platform;

TEST_CASE("format names and fourccs look each other up", "[platform_capture_v4l2]") {
  const char* names[] = {"GREY", "Y16", "Y10", "YUYV", "NV12"};
  const std::uint32_t fourccs[] = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_Y10, V4L2_PIX_FMT_YUYV,
                                   V4L2_PIX_FMT_NV12};
  for (int k = 0; k < 5; ++k) {
    const V4l2FormatInfo* by_name = v4l2FormatByName(names[k]);
    REQUIRE(by_name != nullptr);
    CHECK(by_name->fourcc == fourccs[k]);
    CHECK(v4l2FormatByFourcc(fourccs[k]) == by_name);
  }
  CHECK(v4l2FormatByName("MJPG") == nullptr);
  CHECK(v4l2FormatByName("") == nullptr);
  CHECK(v4l2FormatByFourcc(V4L2_PIX_FMT_MJPEG) == nullptr);
  char text[5];
  v4l2FourccText(V4L2_PIX_FMT_YUYV, text);
  CHECK(std::string(text) == "YUYV");
}

TEST_CASE("row and frame sizes follow each format's layout", "[platform_capture_v4l2]") {
  CHECK(v4l2MinBytesPerLine(*v4l2FormatByName("GREY"), 640) == 640);
  CHECK(v4l2MinBytesPerLine(*v4l2FormatByName("Y16"), 640) == 1280);
  CHECK(v4l2MinBytesPerLine(*v4l2FormatByName("YUYV"), 640) == 1280);
  CHECK(v4l2MinBytesPerLine(*v4l2FormatByName("NV12"), 640) == 640);
  CHECK(v4l2FrameBytes(*v4l2FormatByName("GREY"), 704, 480) == 704u * 480u);
  CHECK(v4l2FrameBytes(*v4l2FormatByName("NV12"), 704, 480) == 704u * 720u);
  CHECK(v4l2FrameBytes(*v4l2FormatByName("NV12"), 704, 5) == 704u * 8u);  // odd height: CbCr rounds up
}

TEST_CASE("Y16 Y10 and YUYV convert to their 8-bit grey values", "[platform_capture_v4l2]") {
  const int width = 4;
  const int height = 2;
  const std::size_t stride = 16;  // two bytes a pixel plus padding
  std::vector<std::uint8_t> src(stride * height, 0xEE);
  std::vector<std::uint8_t> out(width * height, 0);
  const ImageViewMut dst{out.data(), width, height, width};

  SECTION("Y16 keeps the high byte") {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const unsigned sample = static_cast<unsigned>(0x1234 + 0x1111 * (x + y));
        src[y * stride + 2 * x] = static_cast<std::uint8_t>(sample & 0xFF);
        src[y * stride + 2 * x + 1] = static_cast<std::uint8_t>(sample >> 8);
      }
    }
    convertToGrey(*v4l2FormatByName("Y16"), src.data(), stride, dst);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) CHECK(dst.at(x, y) == ((0x1234 + 0x1111 * (x + y)) >> 8));
    }
  }
  SECTION("Y10 drops two bits and saturates above 10 bits") {
    const unsigned samples[] = {0, 3, 4, 1023, 512, 1024, 0xFFFF, 401};
    for (int k = 0; k < 8; ++k) {
      const int y = k / width;
      const int x = k % width;
      src[y * stride + 2 * x] = static_cast<std::uint8_t>(samples[k] & 0xFF);
      src[y * stride + 2 * x + 1] = static_cast<std::uint8_t>(samples[k] >> 8);
    }
    convertToGrey(*v4l2FormatByName("Y10"), src.data(), stride, dst);
    const int expected[] = {0, 0, 1, 255, 128, 255, 255, 100};
    for (int k = 0; k < 8; ++k) CHECK(out[k] == expected[k]);
  }
  SECTION("YUYV keeps the luma bytes") {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        src[y * stride + 2 * x] = static_cast<std::uint8_t>(10 * x + 100 * y);
        src[y * stride + 2 * x + 1] = 0x80;
      }
    }
    convertToGrey(*v4l2FormatByName("YUYV"), src.data(), stride, dst);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) CHECK(dst.at(x, y) == 10 * x + 100 * y);
    }
  }
}
