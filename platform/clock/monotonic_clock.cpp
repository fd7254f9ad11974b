// SPDX-License-Identifier: Apache-2.0
#include "platform/clock/monotonic_clock.hpp"

#include <ctime>

namespace fidpose::platform {

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace fidpose::platform
