// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/frame_time.hpp"

#include "core/time_arith.hpp"

namespace fidpose::node {

std::int64_t frameTimeUs(const platform::CapturedFrame& frame, const TimestampWindow& window,
                         bool* restamped) {
  *restamped = false;
  if (!window.enabled) return frame.t_capture_us;
  const std::int64_t receive_us = frame.t_ready_ns / 1000;
  const std::int64_t lo = saturatingSub(receive_us, window.past_us);
  const std::int64_t hi = saturatingAdd(receive_us, window.future_us);
  if (frame.t_capture_us >= lo && frame.t_capture_us <= hi) return frame.t_capture_us;
  *restamped = true;
  return receive_us;
}

}  // namespace fidpose::node
