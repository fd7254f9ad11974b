// SPDX-License-Identifier: Apache-2.0
// Exposure and gain controls against the fake kernel: set when offered (auto exposure switched off first),
// clamped to the control's range with a warning, a warning and no failure when not offered.
#include <catch2/catch.hpp>

#include <linux/videodev2.h>

#include <string>
#include <vector>

#include "v4l2_test_support.hpp"

using namespace fidpose;
using namespace fidpose::platform;
using fidpose::test::FakeControl;
using fidpose::test::FakeV4l2Device;
using fidpose::test::FakeV4l2Spec;

namespace {

FakeControl control(std::uint32_t id, std::uint32_t type, std::int32_t minimum, std::int32_t maximum,
                    std::int32_t step, std::int32_t value) {
  FakeControl c;
  c.id = id;
  c.type = type;
  c.minimum = minimum;
  c.maximum = maximum;
  c.step = step;
  c.value = value;
  return c;
}

FakeV4l2Spec specWithControls(bool analogue_gain) {
  FakeV4l2Spec spec = test::fakeSpecFor(V4L2_PIX_FMT_GREY);
  // A UVC camera's usual set: auto exposure in aperture-priority mode, exposure in 100 us units.
  spec.controls.push_back(
      control(V4L2_CID_EXPOSURE_AUTO, V4L2_CTRL_TYPE_MENU, 0, 3, 1, V4L2_EXPOSURE_APERTURE_PRIORITY));
  spec.controls.push_back(control(V4L2_CID_EXPOSURE_ABSOLUTE, V4L2_CTRL_TYPE_INTEGER, 3, 2047, 1, 250));
  spec.controls.push_back(control(analogue_gain ? V4L2_CID_ANALOGUE_GAIN : V4L2_CID_GAIN,
                                  V4L2_CTRL_TYPE_INTEGER, 16, 248, 8, 16));
  return spec;
}

std::unique_ptr<V4l2Source> openWith(FakeV4l2Device& fake, int exposure_us, int gain, int sharpness = -1) {
  V4l2Config config = test::fakeConfig();
  config.exposure_us = exposure_us;
  config.gain = gain;
  config.sharpness = sharpness;
  std::unique_ptr<V4l2Source> source;
  REQUIRE(openV4l2Source(config, &fake, &source).ok());
  return source;
}

}  // namespace

TEST_CASE("exposure and gain are set when offered with auto exposure off first", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(specWithControls(false));
  auto source = openWith(fake, 20000, 64);
  CHECK(fake.controlValue(V4L2_CID_EXPOSURE_AUTO) == V4L2_EXPOSURE_MANUAL);
  CHECK(fake.controlValue(V4L2_CID_EXPOSURE_ABSOLUTE) == 200);  // 20 ms in 100 us units
  CHECK(fake.controlValue(V4L2_CID_GAIN) == 64);
  const std::vector<std::uint32_t> order{V4L2_CID_EXPOSURE_AUTO, V4L2_CID_EXPOSURE_ABSOLUTE, V4L2_CID_GAIN};
  CHECK(fake.controlWrites() == order);
  CHECK(source->warnings().empty());
}

TEST_CASE("analogue gain is used when the device has no plain gain", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(specWithControls(true));
  auto source = openWith(fake, -1, 96);
  CHECK(fake.controlValue(V4L2_CID_ANALOGUE_GAIN) == 96);
  CHECK(fake.controlValue(V4L2_CID_EXPOSURE_AUTO) == V4L2_EXPOSURE_APERTURE_PRIORITY);  // not asked
  CHECK(fake.controlWrites().size() == 1);
  CHECK(source->warnings().empty());
}

TEST_CASE("values outside a control's range are clamped and said so", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(specWithControls(false));
  auto source = openWith(fake, 1000000, 1000);
  CHECK(fake.controlValue(V4L2_CID_EXPOSURE_ABSOLUTE) == 2047);
  CHECK(fake.controlValue(V4L2_CID_GAIN) == 248);
  const std::string& warnings = source->warnings();
  CHECK(warnings.find("exposure_us 1000000 clamped to 204700 us") != std::string::npos);
  CHECK(warnings.find("gain 1000 clamped to 248") != std::string::npos);

  FakeV4l2Device fake_step(specWithControls(false));
  auto stepped = openWith(fake_step, -1, 21);  // between steps of 8 from 16: the nearest is 24
  CHECK(fake_step.controlValue(V4L2_CID_GAIN) == 24);
  CHECK(stepped->warnings().find("gain 21 clamped to 24") != std::string::npos);
}

TEST_CASE("controls the device lacks give warnings not failures", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
  auto source = openWith(fake, 10000, 5);
  const std::string& warnings = source->warnings();
  CHECK(warnings.find("V4L2_CID_EXPOSURE_ABSOLUTE") != std::string::npos);
  CHECK(warnings.find("gain 5") != std::string::npos);
  CHECK(fake.controlWrites().empty());
  REQUIRE(source->start().ok());
  CapturedFrame frame;
  CHECK(source->acquire(100, &frame).ok());
}

TEST_CASE("controls are left alone when not configured", "[platform_capture_v4l2]") {
  FakeV4l2Device fake(specWithControls(false));
  auto source = openWith(fake, -1, -1);
  CHECK(fake.controlWrites().empty());
  CHECK(fake.controlValue(V4L2_CID_EXPOSURE_ABSOLUTE) == 250);
  CHECK(source->warnings().empty());
}

TEST_CASE("the camera's sharpening is set when asked, clamped to its range, and said when not offered",
          "[platform_capture_v4l2]") {
  // A UVC camera's sharpness control: 0..7, default 3 (its sharpening on).
  FakeV4l2Spec spec = specWithControls(false);
  spec.controls.push_back(control(V4L2_CID_SHARPNESS, V4L2_CTRL_TYPE_INTEGER, 0, 7, 1, 3));
  {
    FakeV4l2Device fake(spec);
    auto source = openWith(fake, -1, -1, 0);
    CHECK(fake.controlValue(V4L2_CID_SHARPNESS) == 0);
    CHECK(fake.controlWrites() == std::vector<std::uint32_t>{V4L2_CID_SHARPNESS});
    CHECK(source->warnings().empty());
  }
  {
    FakeV4l2Device fake(spec);
    auto source = openWith(fake, -1, -1, 50);
    CHECK(fake.controlValue(V4L2_CID_SHARPNESS) == 7);
    CHECK(source->warnings().find("sharpness 50 clamped to 7 (V4L2_CID_SHARPNESS range 0..7)") !=
          std::string::npos);
  }
  {
    FakeV4l2Device fake(spec);
    auto source = openWith(fake, -1, -1, -1);  // left to the camera
    CHECK(fake.controlValue(V4L2_CID_SHARPNESS) == 3);
    CHECK(fake.controlWrites().empty());
  }
  {
    FakeV4l2Device fake(test::fakeSpecFor(V4L2_PIX_FMT_GREY));
    auto source = openWith(fake, -1, -1, 0);
    CHECK(source->warnings().find("sharpness 0: the device offers no V4L2_CID_SHARPNESS") !=
          std::string::npos);
    REQUIRE(source->start().ok());
  }
}
