// SPDX-License-Identifier: Apache-2.0
// The V4L2 source on a real /dev/video* device, when the machine has one; skipped with a message otherwise.
#include <catch2/catch.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "platform/capture/capture_config.hpp"

using namespace fidpose;
using namespace fidpose::platform;

TEST_CASE("a real capture device streams frames", "[platform_capture_v4l2][hardware]") {
  std::vector<std::string> devices;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video", 0) == 0) devices.push_back(entry.path().string());
  }
  if (devices.empty()) {
    WARN("no /dev/video* device on this machine: real-device test skipped");
    return;
  }
  std::unique_ptr<FrameSource> source;
  std::string tried;
  for (const std::string& device : devices) {
    V4l2Config config;
    config.device = device;
    config.width = 640;
    config.height = 480;
    const Status status = openV4l2Source(config, &source);
    if (status.ok()) break;
    tried += device + ": " + (status.detail != nullptr ? status.detail : "?") + "; ";
  }
  if (source == nullptr) {
    WARN("no /dev/video* node is a usable capture device (" + tried + "): real-device test skipped");
    return;
  }
  REQUIRE(source->start().ok());
  int frames = 0;
  for (int attempt = 0; attempt < 30 && frames < 5; ++attempt) {
    CapturedFrame frame;
    if (source->acquire(2000, &frame).ok()) {
      CHECK(frame.image.valid());
      CHECK(frame.image.width == source->width());
      CHECK(frame.t_capture_us > 0);
      source->release(frame.slot);
      ++frames;
    }
  }
  CHECK(frames == 5);
  source->stop();
}

TEST_CASE("the real kernel interface reports a missing node and a node that is no V4L2 device",
          "[platform_capture_v4l2]") {
  std::unique_ptr<FrameSource> source;
  V4l2Config config;
  config.device = "/dev/fidpose-no-such-video-node";
  Status status = openV4l2Source(config, &source);
  CHECK(status.code == StatusCode::kUnavailable);
  CHECK(std::string(status.detail) == "the device node does not exist");
  CHECK(source == nullptr);
  if (!std::filesystem::exists("/dev/null")) {
    WARN("no /dev/null: the non-V4L2 node check skipped");
    return;
  }
  config.device = "/dev/null";  // opens, but VIDIOC_QUERYCAP fails with ENOTTY
  status = openV4l2Source(config, &source);
  CHECK(status.code == StatusCode::kInvalidArgument);
  CHECK(std::string(status.detail).find("not a V4L2 device") != std::string::npos);
  CHECK(source == nullptr);
}
