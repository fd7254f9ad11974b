// SPDX-License-Identifier: Apache-2.0
// Negotiation against the fake kernel: capabilities, format choice, the driver's nearest size and row
// pitch, frame rate, buffer count, and refusals that name their reason.
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "v4l2_test_support.hpp"

using namespace fidpose;
using namespace fidpose::platform;
using fidpose::test::FakeV4l2Device;
using fidpose::test::FakeV4l2Spec;

namespace {

std::ptrdiff_t positionOf(const std::vector<unsigned long>& log, unsigned long request) {
  const auto it = std::find(log.begin(), log.end(), request);
  return it == log.end() ? -1 : it - log.begin();
}

}  // namespace

TEST_CASE("each pixel format negotiates the nearest size and the driver's row pitch",
          "[platform_capture_v4l2]") {
  struct Case {
    const char* name;
    std::uint32_t fourcc;
    std::size_t bytes_per_line;  // 652 pixels rounded up to 64 bytes
    std::size_t frame_bytes;
  };
  const Case cases[] = {{"GREY", V4L2_PIX_FMT_GREY, 704, 704 * 490},
                        {"Y16", V4L2_PIX_FMT_Y16, 1344, 1344 * 490},
                        {"Y10", V4L2_PIX_FMT_Y10, 1344, 1344 * 490},
                        {"YUYV", V4L2_PIX_FMT_YUYV, 1344, 1344 * 490},
                        {"NV12", V4L2_PIX_FMT_NV12, 704, 704 * 735}};
  for (const Case& c : cases) {
    CAPTURE(c.name);
    FakeV4l2Spec spec = test::fakeSpecFor(c.fourcc);
    spec.sizes = {{652, 490}, {1280, 960}, {1920, 1080}};
    FakeV4l2Device fake(spec);
    V4l2Config config = test::fakeConfig(c.name);
    config.width = 700;  // nearest: 652 x 490
    config.height = 500;
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(config, &fake, &source).ok());
    CHECK(source->width() == 652);
    CHECK(source->height() == 490);
    CHECK(source->negotiated().format->fourcc == c.fourcc);
    CHECK(source->negotiated().bytes_per_line == c.bytes_per_line);
    CHECK(source->negotiated().frame_bytes == c.frame_bytes);
    CHECK(fake.format().pixelformat == c.fourcc);
    CHECK(source->bufferCount() == 4);
    CHECK(source->frameRate() == Approx(30.0));
    CHECK(source->state() == CaptureState::kClosed);
    CHECK(std::string(source->negotiated().card) == "Fake camera");
    CHECK(std::string(source->name()) == "v4l2");
    CHECK(fake.mappings() == 4);
  }
}

TEST_CASE("negotiation runs in the V4L2 order and streams only from start", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig(), &fake, &source).ok());
  const auto& log = fake.ioctlLog();
  const auto querycap = positionOf(log, VIDIOC_QUERYCAP);
  const auto enum_fmt = positionOf(log, VIDIOC_ENUM_FMT);
  const auto s_fmt = positionOf(log, VIDIOC_S_FMT);
  const auto s_parm = positionOf(log, VIDIOC_S_PARM);
  const auto reqbufs = positionOf(log, VIDIOC_REQBUFS);
  const auto querybuf = positionOf(log, VIDIOC_QUERYBUF);
  CHECK(querycap == 0);
  CHECK(enum_fmt > querycap);
  CHECK(s_fmt > enum_fmt);
  CHECK(s_parm > s_fmt);
  CHECK(reqbufs > s_parm);
  CHECK(querybuf > reqbufs);
  CHECK(positionOf(log, VIDIOC_STREAMON) == -1);
  CHECK_FALSE(fake.streaming());
  REQUIRE(source->start().ok());
  CHECK(fake.streaming());
  CHECK(fake.queuedBuffers() == 4);
  CHECK(source->state() == CaptureState::kStreaming);
}

TEST_CASE("the first readable format the device lists is taken when none is configured",
          "[platform_capture_v4l2]") {
  FakeV4l2Spec spec;
  spec.formats = {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_GREY};
  FakeV4l2Device fake(spec);
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig(""), &fake, &source).ok());
  CHECK(source->negotiated().format->fourcc == V4L2_PIX_FMT_YUYV);

  FakeV4l2Device fake_grey(spec);
  std::unique_ptr<V4l2Source> grey;  // after its device: destroyed before it
  REQUIRE(openV4l2Source(test::fakeConfig("GREY"), &fake_grey, &grey).ok());
  CHECK(grey->negotiated().format->fourcc == V4L2_PIX_FMT_GREY);
}

TEST_CASE("frame rate is the driver's answer", "[platform_capture_v4l2]") {
  SECTION("the nearest supported rate") {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
    V4l2Config config = test::fakeConfig();
    config.fps = 14.0;
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(config, &fake, &source).ok());
    CHECK(source->frameRate() == Approx(15.0));
    CHECK(fake.timePerFrame().denominator == 15);
  }
  SECTION("a driver without frame intervals keeps and reports its own") {
    FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_GREY);
    spec.rates_fps.clear();
    FakeV4l2Device fake(spec);
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig(), &fake, &source).ok());
    CHECK(source->frameRate() == Approx(30.0));  // the fake's fixed 1/30 s
    CHECK(positionOf(fake.ioctlLog(), VIDIOC_S_PARM) == -1);
  }
  SECTION("fps 0 keeps the driver's rate") {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
    V4l2Config config = test::fakeConfig();
    config.fps = 0.0;
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(config, &fake, &source).ok());
    CHECK(source->frameRate() == Approx(30.0));
    CHECK(positionOf(fake.ioctlLog(), VIDIOC_S_PARM) == -1);
  }
}

TEST_CASE("the buffer count is what the driver gives within the limits", "[platform_capture_v4l2]") {
  FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_YUYV);
  spec.min_buffers = 3;
  spec.max_buffers = 6;
  {
    FakeV4l2Device fake(spec);
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig("YUYV", 2), &fake, &source).ok());
    CHECK(source->bufferCount() == 3);
    CHECK(fake.mappings() == 3);
  }
  {
    FakeV4l2Device fake(spec);
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig("YUYV", 16), &fake, &source).ok());
    CHECK(source->bufferCount() == 6);
  }
}

TEST_CASE("config values out of range are refused before the device is touched", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  std::unique_ptr<V4l2Source> source;
  V4l2Config config = test::fakeConfig();
  SECTION("buffers") {
    config.buffers = 1;
    CHECK(openV4l2Source(config, &fake, &source).code == StatusCode::kInvalidArgument);
    config.buffers = 33;
    CHECK(openV4l2Source(config, &fake, &source).code == StatusCode::kInvalidArgument);
  }
  SECTION("size") {
    config.width = 0;
    CHECK(openV4l2Source(config, &fake, &source).code == StatusCode::kInvalidArgument);
  }
  SECTION("frame rate") {
    config.fps = -1.0;
    CHECK(openV4l2Source(config, &fake, &source).code == StatusCode::kInvalidArgument);
  }
  SECTION("pixel format name") {
    config.pixel_format = "RGB3";
    const Status status = openV4l2Source(config, &fake, &source);
    CHECK(status.code == StatusCode::kInvalidArgument);
    CHECK(std::string(status.detail).find("pixel_format") != std::string::npos);
  }
  CHECK(source == nullptr);
  CHECK(fake.openAttempts() == 0);
}

TEST_CASE("a device that cannot give what is configured is refused with the reason",
          "[platform_capture_v4l2]") {
  std::unique_ptr<V4l2Source> source;
  SECTION("missing node") {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
    V4l2Config config = test::fakeConfig();
    config.device = "/dev/video7";
    const Status status = openV4l2Source(config, &fake, &source);
    CHECK(status.code == StatusCode::kUnavailable);
    CHECK(std::string(status.detail) == "the device node does not exist");
  }
  SECTION("format not offered") {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
    const Status status = openV4l2Source(test::fakeConfig("NV12"), &fake, &source);
    CHECK(status.code == StatusCode::kInvalidArgument);
    CHECK(std::string(status.detail).find("pixel format") != std::string::npos);
    CHECK(fake.openDescriptors() == 0);
    CHECK(fake.mappings() == 0);
  }
  SECTION("no readable format") {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_MJPEG));
    const Status status = openV4l2Source(test::fakeConfig(), &fake, &source);
    CHECK(status.code == StatusCode::kInvalidArgument);
    CHECK(fake.openDescriptors() == 0);
  }
  SECTION("multi-planar only") {
    FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_GREY);
    spec.capabilities = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    FakeV4l2Device fake(spec);
    const Status status = openV4l2Source(test::fakeConfig(), &fake, &source);
    CHECK(status.code == StatusCode::kInvalidArgument);
    CHECK(std::string(status.detail).find("multi-planar") != std::string::npos);
  }
  SECTION("no streaming I/O") {
    FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_GREY);
    spec.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
    FakeV4l2Device fake(spec);
    const Status status = openV4l2Source(test::fakeConfig(), &fake, &source);
    CHECK(status.code == StatusCode::kInvalidArgument);
    CHECK(std::string(status.detail).find("streaming") != std::string::npos);
  }
  CHECK(source == nullptr);
}
