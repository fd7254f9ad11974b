// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "core/status.hpp"
#include "platform/capture/v4l2/v4l2_syscalls.hpp"

namespace fidpose::platform {

/// Sets a manual exposure (`exposure_us` >= 0, microseconds; V4L2_CID_EXPOSURE_ABSOLUTE counts 100 us, and
/// V4L2_CID_EXPOSURE_AUTO is switched to manual first when offered), an analogue gain (`gain` >= 0, the
/// driver's units; V4L2_CID_GAIN, else V4L2_CID_ANALOGUE_GAIN) and the sharpening (`sharpness` >= 0,
/// V4L2_CID_SHARPNESS; each is left alone when negative). Values are clamped to the control's range
/// and step. What could not be done as asked (a control not offered, a value clamped, a setting refused)
/// is not a failure: one line per item is appended to `*warnings` when it is not null. Fails only with
/// kUnavailable when the device is gone. Allocates only for the warning text.
Status applyV4l2Controls(V4l2Syscalls& sys, int fd, int exposure_us, int gain, int sharpness,
                         std::string* warnings);

}  // namespace fidpose::platform
