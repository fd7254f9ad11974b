// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_controls.hpp"

#include <linux/videodev2.h>

#include <cerrno>
#include <cmath>
#include <cstdint>

namespace fidpose::platform {
namespace {

bool gone(int result) { return result == -ENODEV || result == -ENXIO; }

// Callers test `warnings` first, so that a reopen (which passes null) builds no text and allocates nothing.
void warn(std::string* warnings, const std::string& line) {
  warnings->append(line);
  warnings->push_back('\n');
}

/// 0 and `*query` filled when the control exists and can be written; -ENOENT when it is not offered
/// (missing, disabled or read-only); another -errno when the query failed.
int queryWritable(V4l2Syscalls& sys, int fd, std::uint32_t id, v4l2_queryctrl* query) {
  *query = {};
  query->id = id;
  const int result = sys.ioctl(fd, VIDIOC_QUERYCTRL, query);
  if (result == -EINVAL) {
    return -ENOENT;
  }
  if (result < 0) {
    return result;
  }
  if ((query->flags & (V4L2_CTRL_FLAG_DISABLED | V4L2_CTRL_FLAG_READ_ONLY)) != 0) {
    return -ENOENT;
  }
  return 0;
}

/// `value` brought into [minimum, maximum] on the control's step grid.
std::int64_t clampToControl(const v4l2_queryctrl& query, std::int64_t value) {
  const std::int64_t lo = query.minimum;
  const std::int64_t hi = query.maximum;
  std::int64_t v = value < lo ? lo : (value > hi ? hi : value);
  const std::int64_t step = query.step > 0 ? query.step : 1;
  v = lo + ((v - lo + step / 2) / step) * step;
  return v > hi ? v - step : v;
}

int setControl(V4l2Syscalls& sys, int fd, std::uint32_t id, std::int64_t value) {
  v4l2_control control{};
  control.id = id;
  control.value = static_cast<std::int32_t>(value);
  return sys.ioctl(fd, VIDIOC_S_CTRL, &control);
}

std::string errnoText(int result) { return "errno " + std::to_string(-result); }

// Sets control `id` (offered, `query` its description) to `requested` brought into its range and step,
// saying so when it was clamped or refused; `label` names the config key in the warnings.
Status setClamped(V4l2Syscalls& sys, int fd, const v4l2_queryctrl& query, std::uint32_t id, const char* name,
                  const char* label, int requested, std::string* warnings) {
  const std::int64_t value = clampToControl(query, requested);
  if (value != requested && warnings != nullptr) {
    warn(warnings, std::string(label) + " " + std::to_string(requested) + " clamped to " +
                       std::to_string(value) + " (" + name + " range " + std::to_string(query.minimum) +
                       ".." + std::to_string(query.maximum) + ")");
  }
  const int result = setControl(sys, fd, id, value);
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result < 0 && warnings != nullptr) {
    warn(warnings, std::string(label) + ": setting " + name + " failed (" + errnoText(result) + ")");
  }
  return Status::success();
}

Status applyExposure(V4l2Syscalls& sys, int fd, int exposure_us, std::string* warnings) {
  v4l2_queryctrl absolute{};
  int result = queryWritable(sys, fd, V4L2_CID_EXPOSURE_ABSOLUTE, &absolute);
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result < 0) {
    if (warnings != nullptr)
      warn(warnings, "exposure_us " + std::to_string(exposure_us) +
                         ": the device offers no V4L2_CID_EXPOSURE_ABSOLUTE; exposure left to the device");
    return Status::success();
  }
  v4l2_queryctrl automatic{};
  result = queryWritable(sys, fd, V4L2_CID_EXPOSURE_AUTO, &automatic);
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result == 0) {
    result = setControl(sys, fd, V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL);
    if (gone(result)) {
      return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
    }
    if (result < 0) {
      if (warnings != nullptr)
        warn(warnings,
             "exposure_us: V4L2_CID_EXPOSURE_AUTO could not be set to manual (" + errnoText(result) + ")");
    }
  }
  // V4L2_CID_EXPOSURE_ABSOLUTE counts units of 100 us.
  const auto wanted = static_cast<std::int64_t>(std::llround(exposure_us / 100.0));
  const std::int64_t value = clampToControl(absolute, wanted);
  if (value != wanted) {
    if (warnings != nullptr)
      warn(warnings, "exposure_us " + std::to_string(exposure_us) + " clamped to " +
                         std::to_string(value * 100) + " us (the device's range " +
                         std::to_string(absolute.minimum * 100LL) + ".." +
                         std::to_string(absolute.maximum * 100LL) + " us)");
  }
  result = setControl(sys, fd, V4L2_CID_EXPOSURE_ABSOLUTE, value);
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result < 0) {
    if (warnings != nullptr)
      warn(warnings, "exposure_us: setting V4L2_CID_EXPOSURE_ABSOLUTE failed (" + errnoText(result) + ")");
  }
  return Status::success();
}

Status applyGain(V4l2Syscalls& sys, int fd, int gain, std::string* warnings) {
  v4l2_queryctrl query{};
  std::uint32_t id = V4L2_CID_GAIN;
  const char* name = "V4L2_CID_GAIN";
  int result = queryWritable(sys, fd, id, &query);
  if (result == -ENOENT) {
    id = V4L2_CID_ANALOGUE_GAIN;
    name = "V4L2_CID_ANALOGUE_GAIN";
    result = queryWritable(sys, fd, id, &query);
  }
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result < 0) {
    if (warnings != nullptr)
      warn(warnings, "gain " + std::to_string(gain) +
                         ": the device offers neither V4L2_CID_GAIN nor V4L2_CID_ANALOGUE_GAIN; gain left to "
                         "the device");
    return Status::success();
  }
  return setClamped(sys, fd, query, id, name, "gain", gain, warnings);
}

Status applySharpness(V4l2Syscalls& sys, int fd, int sharpness, std::string* warnings) {
  v4l2_queryctrl query{};
  int result = queryWritable(sys, fd, V4L2_CID_SHARPNESS, &query);
  if (gone(result)) {
    return Status::failure(StatusCode::kUnavailable, "the device went away while setting controls");
  }
  if (result < 0) {
    if (warnings != nullptr)
      warn(warnings, "sharpness " + std::to_string(sharpness) +
                         ": the device offers no V4L2_CID_SHARPNESS; sharpening left to the device");
    return Status::success();
  }
  return setClamped(sys, fd, query, V4L2_CID_SHARPNESS, "V4L2_CID_SHARPNESS", "sharpness", sharpness,
                    warnings);
}

}  // namespace

Status applyV4l2Controls(V4l2Syscalls& sys, int fd, int exposure_us, int gain, int sharpness,
                         std::string* warnings) {
  if (exposure_us >= 0) {
    const Status status = applyExposure(sys, fd, exposure_us, warnings);
    if (!status.ok()) {
      return status;
    }
  }
  if (gain >= 0) {
    const Status status = applyGain(sys, fd, gain, warnings);
    if (!status.ok()) {
      return status;
    }
  }
  if (sharpness >= 0) {
    return applySharpness(sys, fd, sharpness, warnings);
  }
  return Status::success();
}

}  // namespace fidpose::platform
