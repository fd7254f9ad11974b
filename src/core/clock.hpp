// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose {

/// A monotonic clock in nanoseconds, provided by the platform layer (the core makes no OS calls).
/// A null clock disables stage timing.
using MonotonicClockNs = std::int64_t (*)();

}  // namespace fidpose
