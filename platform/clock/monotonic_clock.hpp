// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose::platform {

/// CLOCK_MONOTONIC in nanoseconds; matches fidpose::MonotonicClockNs for handing to the core.
std::int64_t monotonicNs();

}  // namespace fidpose::platform
