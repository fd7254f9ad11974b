// SPDX-License-Identifier: Apache-2.0
// Faults against the fake kernel: timeouts, EIO, short and corrupt frames, a queue stuck in error,
// unplug (ENODEV) then reopen, a device that comes back different.
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <cerrno>
#include <string>

#include "v4l2_test_support.hpp"

using namespace fidpose;
using namespace fidpose::platform;
using fidpose::test::FakeV4l2Device;

namespace {

std::unique_ptr<V4l2Source> startedSource(FakeV4l2Device& fake, const char* format = "GREY",
                                          int reopen_interval_ms = 500) {
  V4l2Config config = test::fakeConfig(format);
  config.reopen_interval_ms = reopen_interval_ms;
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(config, &fake, &source).ok());
  REQUIRE(source->start().ok());
  return source;
}

/// Acquires and releases one frame; true when it carried the pattern of `sequence`.
bool streamsFrame(V4l2Source& source, std::uint64_t sequence, std::uint32_t driver_sequence) {
  CapturedFrame frame;
  if (!source.acquire(100, &frame).ok()) return false;
  const bool good = frame.sequence == sequence && test::patternMismatches(frame, driver_sequence) == 0;
  source.release(frame.slot);
  return good;
}

}  // namespace

TEST_CASE("a wait without a frame times out and streaming goes on", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake);
  fake.stall(true);
  const std::int64_t before_ns = fake.monotonicNs();
  CapturedFrame frame;
  CHECK(source->acquire(50, &frame).code == StatusCode::kTimeout);
  CHECK(fake.monotonicNs() - before_ns == 50000000);  // it waited the whole timeout
  CHECK(source->stats().timeouts == 1);
  CHECK(source->state() == CaptureState::kStreaming);
  fake.stall(false);
  CHECK(streamsFrame(*source, 0, 0));
}

TEST_CASE("EIO on dequeue is counted and streaming goes on", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake);
  CHECK(streamsFrame(*source, 0, 0));
  fake.failNextDequeue(EIO);
  CapturedFrame frame;
  const Status status = source->acquire(100, &frame);
  CHECK(status.code == StatusCode::kIoError);
  CHECK(std::string(status.detail).find("EIO") != std::string::npos);
  CHECK(source->stats().errors == 1);
  CHECK(source->state() == CaptureState::kStreaming);
  CHECK(streamsFrame(*source, 1, 1));  // the frame that was done is dequeued now
}

TEST_CASE("short and corrupt frames are skipped and their buffers requeued", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_YUYV));
  auto source = startedSource(fake, "YUYV");
  CapturedFrame frame;
  fake.shortNextFrame();
  Status status = source->acquire(100, &frame);
  CHECK(status.code == StatusCode::kIoError);
  CHECK(std::string(status.detail).find("short") != std::string::npos);
  CHECK(fake.queuedBuffers() == 4);  // requeued
  fake.corruptNextFrame();
  status = source->acquire(100, &frame);
  CHECK(status.code == StatusCode::kIoError);
  CHECK(std::string(status.detail).find("corrupt") != std::string::npos);
  CHECK(fake.queuedBuffers() == 4);
  CHECK(source->stats().errors == 2);
  // Frames 0 and 1 were skipped; every buffer still cycles.
  for (std::uint32_t k = 2; k < 12; ++k) CHECK(streamsFrame(*source, k, k));
  CHECK(source->stats().frames == 10);
}

TEST_CASE("a queue stuck in its error state is restarted", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake);
  CHECK(streamsFrame(*source, 0, 0));
  fake.setQueueError();
  CapturedFrame frame;
  int failures = 0;
  while (failures < 20 && !source->acquire(100, &frame).ok()) ++failures;
  CHECK(failures == 8);  // kRestartAfterErrors failed frames, then STREAMOFF / STREAMON
  CHECK(source->stats().errors == 8);
  CHECK(test::patternMismatches(frame, 1) == 0);
  source->release(frame.slot);
  CHECK(fake.streaming());
}

TEST_CASE("unplug makes the source unavailable and it reopens at the interval", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_YUYV));
  auto source = startedSource(fake, "YUYV", 500);
  CHECK(streamsFrame(*source, 0, 0));
  CHECK(streamsFrame(*source, 1, 1));
  fake.unplug();
  CapturedFrame frame;
  const Status lost = source->acquire(100, &frame);
  CHECK(lost.code == StatusCode::kUnavailable);
  CHECK(source->state() == CaptureState::kReopening);
  CHECK(fake.mappings() == 0);
  CHECK(fake.openDescriptors() == 0);

  fake.replugAfterFailedOpens(2);
  const int attempts_before = fake.openAttempts();
  const std::int64_t start_ns = fake.monotonicNs();
  int unavailable = 0;
  Status status;
  while (unavailable < 100) {
    status = source->acquire(100, &frame);
    if (status.code != StatusCode::kUnavailable) break;
    ++unavailable;
  }
  REQUIRE(status.ok());
  const std::int64_t elapsed_ms = (fake.monotonicNs() - start_ns) / 1000000;
  // Three attempts (two fail, the third finds the device) spaced 500 ms apart; each wait took <= 100 ms.
  CHECK(fake.openAttempts() - attempts_before == 3);
  CHECK(elapsed_ms >= 1500);
  CHECK(elapsed_ms <= 1600);
  CHECK(unavailable >= 14);
  CHECK(source->state() == CaptureState::kStreaming);
  CHECK(source->stats().reopens == 1);
  // Sequence numbers go on from where they were; the driver's restarted at 0.
  CHECK(frame.sequence == 2);
  CHECK(test::patternMismatches(frame, 0) == 0);
  source->release(frame.slot);
  CHECK(streamsFrame(*source, 3, 1));
  CHECK(fake.mappings() == 4);
  CHECK(fake.openDescriptors() == 1);
}

TEST_CASE("ENODEV on dequeue is an unplug too", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake, "GREY", 0);
  fake.failNextDequeue(ENODEV);
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);
  CHECK(source->state() == CaptureState::kReopening);
  CHECK(fake.openDescriptors() == 0);
  // The device itself is still there: the next call reopens it at once (interval 0).
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(source->stats().reopens == 1);
}

TEST_CASE("a frame held across an unplug stays valid until released", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_NV12));
  auto source = startedSource(fake, "NV12", 0);
  CapturedFrame held;
  REQUIRE(source->acquire(100, &held).ok());
  fake.unplug();
  fake.replugAfterFailedOpens(0);
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);
  CHECK(fake.mappings() == 1);  // only the held buffer
  CHECK(test::patternMismatches(held, 0) == 0);
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);  // waits for the held frame
  CHECK(fake.openAttempts() == 1);
  source->release(held.slot);
  CHECK(fake.mappings() == 0);
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(source->state() == CaptureState::kStreaming);
  CHECK(fake.mappings() == 4);
}

TEST_CASE("a device that comes back unable to give the format fails with the reason",
          "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake, "GREY", 0);
  fake.unplug();
  fake.replugAfterFailedOpens(0);
  fake.forceSize(320, 240);
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);
  const Status status = source->acquire(100, &frame);
  CHECK(status.code == StatusCode::kUnavailable);
  CHECK(source->state() == CaptureState::kFailed);
  REQUIRE(source->failureReason() != nullptr);
  CHECK(std::string(source->failureReason()).find("frame size") != std::string::npos);
  CHECK(std::string(status.detail) == source->failureReason());
  CHECK(fake.openDescriptors() == 0);
  CHECK(fake.mappings() == 0);
  CHECK(source->start().code == StatusCode::kUnavailable);
}

TEST_CASE("a device unplugged while stopped is reopened after start", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake, "GREY", 0);
  CHECK(streamsFrame(*source, 0, 0));
  source->stop();
  fake.unplug();
  CHECK(source->start().code == StatusCode::kUnavailable);
  CHECK(source->state() == CaptureState::kReopening);
  CHECK(fake.openDescriptors() == 0);
  CHECK(fake.mappings() == 0);
  fake.replugAfterFailedOpens(1);
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).code == StatusCode::kUnavailable);  // one failed attempt
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(source->stats().reopens == 1);
  CHECK(test::patternMismatches(frame, 0) == 0);
}

TEST_CASE("a dequeued buffer the driver did not own is counted and refused, nothing re-queued",
          "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake);
  CapturedFrame held;
  REQUIRE(source->acquire(100, &held).ok());
  REQUIRE(held.sequence == 0);
  const int queued_before = fake.queuedBuffers();
  CapturedFrame frame;
  SECTION("the index of a frame still held") {
    fake.misreportNextIndex(static_cast<std::uint32_t>(held.slot));
    const Status status = source->acquire(100, &frame);
    CHECK(status.code == StatusCode::kIoError);
    CHECK(std::string(status.detail).find("not queued") != std::string::npos);
  }
  SECTION("an index beyond the buffers") {
    fake.misreportNextIndex(99);
    CHECK(source->acquire(100, &frame).code == StatusCode::kIoError);
  }
  CHECK(source->stats().bad_buffers == 1);
  CHECK(source->stats().errors == 1);
  // The held frame was not handed out twice nor given to the driver, and its pixels are intact.
  CHECK(fake.queuedBuffers() == queued_before - 1);  // the buffer the driver consumed is its own loss
  CHECK(test::patternMismatches(held, 0) == 0);
  source->release(held.slot);
  // Streaming goes on with the buffers that are left.
  for (int k = 0; k < 8; ++k) {
    REQUIRE(source->acquire(100, &frame).ok());
    CHECK(frame.slot != -1);
    source->release(frame.slot);
  }
  CHECK(source->stats().bad_buffers == 1);
}

TEST_CASE("extreme driver timestamps saturate instead of overflowing", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = startedSource(fake);
  CapturedFrame frame;
  fake.stampNextDequeue(INT64_MAX, 999999);
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(frame.t_capture_us == INT64_MAX);
  source->release(frame.slot);
  fake.stampNextDequeue(INT64_MIN, -999999);
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(frame.t_capture_us == INT64_MIN);
  source->release(frame.slot);
  fake.stampNextDequeue(12, 345678);
  REQUIRE(source->acquire(100, &frame).ok());
  CHECK(frame.t_capture_us == 12'345'678);
  source->release(frame.slot);
}
