// SPDX-License-Identifier: Apache-2.0
// Steady streaming (conversion, in-place views, timeouts and skipped frames included) makes no heap
// allocation in acquire() and release().
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <cerrno>

#include "support/alloc_counter.hpp"
#include "v4l2_test_support.hpp"

using namespace fidpose;
using namespace fidpose::platform;
using fidpose::test::FakeV4l2Device;

TEST_CASE("acquire and release do not allocate in steady streaming", "[platform_capture_v4l2][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  const char* names[] = {"GREY", "Y16", "Y10", "YUYV", "NV12"};
  const std::uint32_t fourccs[] = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_Y10, V4L2_PIX_FMT_YUYV,
                                   V4L2_PIX_FMT_NV12};
  for (int f = 0; f < 5; ++f) {
    CAPTURE(names[f]);
    FakeV4l2Device fake(test::fakeSpecFor(fourccs[f]));
    std::unique_ptr<V4l2Source> source;
    REQUIRE(openV4l2Source(test::fakeConfig(names[f]), &fake, &source).ok());
    REQUIRE(source->start().ok());
    int frames = 0;
    int other = 0;
    const test::AllocationScope scope;
    for (int k = 0; k < 100; ++k) {
      if (k == 20) fake.stall(true);
      if (k == 21) fake.stall(false);
      if (k == 40) fake.failNextDequeue(EIO);
      if (k == 60) fake.shortNextFrame();
      CapturedFrame frame;
      if (source->acquire(100, &frame).ok()) {
        ++frames;
        source->release(frame.slot);
      } else {
        ++other;
      }
    }
    CHECK(scope.count() == 0);
    CHECK(frames == 97);
    CHECK(other == 3);
  }
}
