// SPDX-License-Identifier: Apache-2.0
// Streaming against the fake kernel: pixels per format (GREY and NV12 as views of the mmap buffer),
// driver time stamps and sequence numbers, held-frame capacity, stop and start, clean teardown.
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <vector>

#include "v4l2_test_support.hpp"

using namespace fidpose;
using namespace fidpose::platform;
using fidpose::test::FakeV4l2Device;
using fidpose::test::FakeV4l2Spec;

TEST_CASE("frames of every format carry the grey pattern and in-place formats point into the buffer",
          "[platform_capture_v4l2]") {
  struct Case {
    const char* name;
    std::uint32_t fourcc;
    bool in_place;
  };
  const Case cases[] = {{"GREY", V4L2_PIX_FMT_GREY, true},
                        {"Y16", V4L2_PIX_FMT_Y16, false},
                        {"Y10", V4L2_PIX_FMT_Y10, false},
                        {"YUYV", V4L2_PIX_FMT_YUYV, false},
                        {"NV12", V4L2_PIX_FMT_NV12, true}};
  for (const Case& c : cases) {
    CAPTURE(c.name);
    FakeV4l2Spec spec = test::fakeSpecFor(c.fourcc);
    spec.sizes = {{652, 490}};  // padded rows: 652 is no multiple of 64
    FakeV4l2Device fake(spec);
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig(c.name), &fake, &source).ok());
    REQUIRE(source->start().ok());
    for (std::uint32_t k = 0; k < 10; ++k) {  // more frames than buffers: every buffer cycles
      CapturedFrame frame;
      REQUIRE(source->acquire(100, &frame).ok());
      CHECK(frame.sequence == k);
      CHECK(frame.image.width == 652);
      CHECK(frame.image.height == 490);
      CHECK(test::patternMismatches(frame, k) == 0);
      REQUIRE(frame.slot >= 0);
      REQUIRE(frame.slot < source->bufferCount());
      const std::uint8_t* buffer = fake.bufferMemory(frame.slot);
      const bool inside =
          frame.image.data >= buffer && frame.image.data < buffer + fake.bufferLength(frame.slot);
      if (c.in_place) {
        CHECK(frame.image.data == buffer);
        CHECK(frame.image.stride == static_cast<std::ptrdiff_t>(fake.format().bytesperline));
      } else {
        CHECK_FALSE(inside);
        CHECK(frame.image.stride == 652);
      }
      source->release(frame.slot);
    }
    CHECK(source->stats().frames == 10);
    CHECK(source->stats().errors == 0);
  }
}

TEST_CASE("time stamps come from the driver and sequence gaps are counted as lost",
          "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig(), &fake, &source).ok());
  REQUIRE(source->start().ok());
  std::vector<CapturedFrame> frames;
  for (int k = 0; k < 6; ++k) {
    if (k == 3) fake.skipFrames(2);
    CapturedFrame frame;
    REQUIRE(source->acquire(100, &frame).ok());
    // The fake stamps a frame with its clock when the frame completes, before it is dequeued.
    CHECK(frame.t_capture_us == fake.monotonicNs() / 1000);
    CHECK(frame.t_ready_ns == fake.monotonicNs());
    frames.push_back(frame);
    source->release(frame.slot);
  }
  CHECK(frames[1].t_capture_us - frames[0].t_capture_us == 33333);  // 30 fps
  CHECK(frames[2].sequence == 2);
  CHECK(frames[3].sequence == 5);
  CHECK(frames[5].sequence == 7);
  CHECK(source->stats().source_lost == 2);
  CHECK(test::patternMismatches(frames[5], 7) == 0);
}

TEST_CASE("without monotonic driver stamps the dequeue time is used", "[platform_capture_v4l2]") {
  FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_GREY);
  spec.monotonic_timestamps = false;
  FakeV4l2Device fake(spec);
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig(), &fake, &source).ok());
  REQUIRE(source->start().ok());
  CapturedFrame frame;
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(frame.t_capture_us == frame.t_ready_ns / 1000);
}

TEST_CASE("holding all buffers but one refuses the next frame until one is released",
          "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_YUYV));
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig("YUYV", 4), &fake, &source).ok());
  REQUIRE(source->start().ok());
  CapturedFrame held[3];
  for (std::uint32_t k = 0; k < 3; ++k) REQUIRE(source->acquire(100, &held[k]).ok());
  CapturedFrame extra;
  CHECK(source->acquire(100, &extra).code == StatusCode::kCapacityExceeded);
  // Converted planes are per buffer: the held frames are intact.
  for (std::uint32_t k = 0; k < 3; ++k) CHECK(test::patternMismatches(held[k], k) == 0);
  source->release(held[1].slot);
  source->release(held[1].slot);  // a second release of the same slot is ignored
  REQUIRE(source->acquire(100, &extra).ok());
  CHECK(extra.sequence == 3);
  CHECK(test::patternMismatches(held[0], 0) == 0);
  CHECK(test::patternMismatches(held[2], 2) == 0);
  source->release(-1);  // out of range: ignored
  source->release(99);
}

TEST_CASE("stop gives every buffer back and start streams again", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(test::fakeConfig(), &fake, &source).ok());
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);  // not started
  REQUIRE(source->start().ok());
  REQUIRE(source->acquire(100, &frame).ok());
  source->stop();
  CHECK_FALSE(fake.streaming());
  CHECK(source->state() == CaptureState::kClosed);
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);
  REQUIRE(source->start().ok());
  CHECK(fake.queuedBuffers() == 4);  // the frame held across stop was given back too
  for (int k = 0; k < 8; ++k) {
    REQUIRE(source->acquire(100, &frame).ok());
    source->release(frame.slot);
  }
  CHECK(source->stats().frames == 8);  // counters restart with start()
}

TEST_CASE("destroying the source unmaps its buffers and closes the device", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_NV12));
  {
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig("NV12"), &fake, &source).ok());
    REQUIRE(source->start().ok());
    CapturedFrame frame;
    REQUIRE(source->acquire(100, &frame).ok());
    CHECK(fake.mappings() == 4);
    CHECK(fake.openDescriptors() == 1);
  }
  CHECK(fake.mappings() == 0);
  CHECK(fake.openDescriptors() == 0);
  CHECK_FALSE(fake.streaming());
}
