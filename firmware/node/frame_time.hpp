// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "platform/capture/frame_source.hpp"

namespace fidpose::node {

/// Where a frame's capture stamp is believed: within [receive - past_us, receive + future_us], the receive
/// time being the frame's hand-out (CapturedFrame::t_ready_ns, CLOCK_MONOTONIC). Disabled for sources whose
/// stamps are not on that clock by design (sim: the scene's clock).
struct TimestampWindow {
  bool enabled = true;
  std::int64_t past_us = 1'000'000;
  std::int64_t future_us = 10'000;
};

/// The time the frame path uses for `frame`, microseconds: its capture stamp when the window is disabled
/// or the stamp is inside it, else the receive time, with `*restamped` set. Any int64 values are safe
/// (saturating arithmetic). Frame path: no allocation.
std::int64_t frameTimeUs(const platform::CapturedFrame& frame, const TimestampWindow& window,
                         bool* restamped);

}  // namespace fidpose::node
