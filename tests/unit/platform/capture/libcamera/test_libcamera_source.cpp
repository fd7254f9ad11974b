// SPDX-License-Identifier: Apache-2.0
// The libcamera capture's format and configuration rules, tested without a camera; and a real-device
// run that skips when libcamera lists no camera.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/libcamera/grey_format.hpp"
#include "platform/capture/libcamera/libcamera_config_rules.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {
constexpr std::uint32_t kR8 = fourccCode('R', '8', ' ', ' ');
constexpr std::uint32_t kNV12 = fourccCode('N', 'V', '1', '2');
constexpr std::uint32_t kNV21 = fourccCode('N', 'V', '2', '1');
constexpr std::uint32_t kYU12 = fourccCode('Y', 'U', '1', '2');
constexpr std::uint32_t kYUYV = fourccCode('Y', 'U', 'Y', 'V');
constexpr std::uint32_t kUYVY = fourccCode('U', 'Y', 'V', 'Y');
constexpr std::uint32_t kRGB888 = fourccCode('R', 'G', '2', '4');
constexpr std::uint32_t kSBGGR10 = fourccCode('B', 'G', '1', '0');
}  // namespace

TEST_CASE("pixel formats map to their grey layout and others are refused", "[platform_capture][libcamera]") {
  // libcamera's fourcc of R8 is the little-endian code of "R8  ".
  CHECK(kR8 == 0x20203852u);
  CHECK(greyFormatOf(kR8).layout == GreyLayout::kPlane);
  CHECK(greyFormatOf(kNV12).layout == GreyLayout::kPlane);
  CHECK(greyFormatOf(kNV21).layout == GreyLayout::kPlane);
  CHECK(greyFormatOf(kYU12).layout == GreyLayout::kPlane);
  CHECK(std::string(greyFormatOf(kYU12).name) == "YUV420");
  CHECK(greyFormatOf(kYUYV).layout == GreyLayout::kPackedEven);
  CHECK(greyFormatOf(kUYVY).layout == GreyLayout::kPackedOdd);
  CHECK(greyFormatOf(fourccCode('Y', 'V', 'Y', 'U')).layout == GreyLayout::kPackedEven);
  CHECK(greyFormatOf(fourccCode('V', 'Y', 'U', 'Y')).layout == GreyLayout::kPackedOdd);
  CHECK(greyFormatOf(kRGB888).layout == GreyLayout::kRefused);
  CHECK(greyFormatOf(kSBGGR10).layout == GreyLayout::kRefused);
  char name[5];
  fourccName(kRGB888, name);
  CHECK(std::string(name) == "RG24");
}

TEST_CASE("the stream format is the requested one or the most direct grey offered",
          "[platform_capture][libcamera]") {
  GreyFormat chosen;
  const std::vector<std::uint32_t> yuv = {kRGB888, kYUYV, kNV12};
  REQUIRE(chooseGreyFormat(yuv, "", &chosen).ok());
  CHECK(chosen.fourcc == kNV12);  // in place beats a copy
  const std::vector<std::uint32_t> mono = {kYUYV, kR8};
  REQUIRE(chooseGreyFormat(mono, "", &chosen).ok());
  CHECK(chosen.fourcc == kR8);
  REQUIRE(chooseGreyFormat(yuv, "YUYV", &chosen).ok());
  CHECK(chosen.fourcc == kYUYV);

  GreyFormat untouched;
  Status s = chooseGreyFormat(yuv, "R8", &untouched);
  CHECK(s.code == StatusCode::kUnavailable);
  CHECK(untouched.fourcc == 0);
  s = chooseGreyFormat(yuv, "RGB888", &untouched);
  CHECK(s.code == StatusCode::kInvalidArgument);
  CHECK_THAT(s.detail, Catch::Contains("pixel_format"));
  const std::vector<std::uint32_t> colour_only = {kRGB888, kSBGGR10};
  s = chooseGreyFormat(colour_only, "", &untouched);
  CHECK(s.code == StatusCode::kUnavailable);
  CHECK_THAT(s.detail, Catch::Contains("no grey or YUV format"));
}

TEST_CASE("a negotiated stream must hold its grey plane", "[platform_capture][libcamera]") {
  CHECK(checkNegotiatedStream(kNV12, 1280, 960, 1280, 1280 * 960).ok());
  CHECK(checkNegotiatedStream(kR8, 1280, 960, 1344, 1344 * 960).ok());
  CHECK(checkNegotiatedStream(kYUYV, 640, 480, 1280, 1280 * 480).ok());
  CHECK(checkNegotiatedStream(kYUYV, 640, 480, 640, 1280 * 480).code ==
        StatusCode::kRefused);  // stride < 2 w
  CHECK(checkNegotiatedStream(kR8, 1280, 960, 1024, 1280 * 960).code == StatusCode::kRefused);
  CHECK(checkNegotiatedStream(kR8, 1280, 960, 1280, 1280 * 959).code == StatusCode::kRefused);
  CHECK(checkNegotiatedStream(kR8, 0, 960, 1280, 1280 * 960).code == StatusCode::kRefused);
  const Status s = checkNegotiatedStream(kRGB888, 640, 480, 1920, 1920 * 480);
  CHECK(s.code == StatusCode::kRefused);
  CHECK_THAT(s.detail, Catch::Contains("without grey"));
}

TEST_CASE("packed 4:2:2 frames give their Y samples", "[platform_capture][libcamera]") {
  // 4 x 2 pixels, stride 10 bytes (2 of padding): YUYV = Y0 U Y1 V ...
  std::vector<std::uint8_t> packed(20, 0xff);
  for (int r = 0; r < 2; ++r)
    for (int x = 0; x < 4; ++x) {
      packed[static_cast<std::size_t>(r * 10 + 2 * x)] = static_cast<std::uint8_t>(10 * r + x);   // Y
      packed[static_cast<std::size_t>(r * 10 + 2 * x + 1)] = static_cast<std::uint8_t>(200 + x);  // chroma
    }
  std::vector<std::uint8_t> y(8, 0);
  extractPackedY(packed.data(), 4, 2, 10, GreyLayout::kPackedEven, y.data());
  CHECK(y == std::vector<std::uint8_t>{0, 1, 2, 3, 10, 11, 12, 13});
  extractPackedY(packed.data(), 4, 2, 10, GreyLayout::kPackedOdd, y.data());
  CHECK(y == std::vector<std::uint8_t>{200, 201, 202, 203, 200, 201, 202, 203});
}

TEST_CASE("libcamera configurations are checked before any camera is opened",
          "[platform_capture][libcamera]") {
  LibcameraConfig good;
  CHECK(validateLibcameraConfig(good).ok());
  LibcameraConfig c = good;
  c.width = 0;
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("width"));
  c = good;
  c.height = 20000;
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("height"));
  c = good;
  c.fps = -1;
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("fps"));
  c = good;
  c.buffers = 1;
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("buffers"));
  c = good;
  c.reopen_interval_ms = -1;
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("reopen_interval_ms"));
  c = good;
  c.pixel_format = "MJPEG";
  CHECK_THAT(validateLibcameraConfig(c).detail, Catch::Contains("pixel_format"));
  c = good;
  c.pixel_format = "NV12";
  CHECK(validateLibcameraConfig(c).ok());
  std::unique_ptr<FrameSource> source;
  c.buffers = 40;
  CHECK(openLibcameraSource(c, &source).code == StatusCode::kInvalidArgument);
  CHECK(source == nullptr);
  CHECK(frameDurationUs(30.0) == 33333);
  CHECK(frameDurationUs(0.0) == 0);
}

TEST_CASE("a real libcamera camera streams grey frames", "[platform_capture][libcamera][hardware]") {
  LibcameraConfig config;
  config.width = 640;
  config.height = 480;
  std::unique_ptr<FrameSource> source;
  const Status s = openLibcameraSource(config, &source);
  if (s.code == StatusCode::kUnavailable) {
    WARN(std::string("no usable libcamera camera (") + (s.detail != nullptr ? s.detail : "") + "): skipped");
    return;
  }
  INFO((s.detail != nullptr ? s.detail : ""));
  REQUIRE(s.ok());
  CHECK(std::string(source->name()) == "libcamera");
  REQUIRE(source->start().ok());
  std::uint64_t last = 0;
  for (int k = 0; k < 10; ++k) {
    CapturedFrame f;
    REQUIRE(source->acquire(2000, &f).ok());
    CHECK(f.image.valid());
    CHECK(f.image.width == source->width());
    if (k > 0) CHECK(f.sequence > last);
    last = f.sequence;
    source->release(f.slot);
  }
  source->stop();
  CHECK(source->state() == CaptureState::kClosed);
}
