// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace fidpose::node {

/// Blocks SIGTERM and SIGINT in the calling thread, and so in every thread it creates afterwards, so that
/// they are taken with waitStopSignal() instead of ending the process. Call before starting threads.
/// False when the mask could not be set.
bool blockStopSignals();

/// Restores the calling thread's signal mask to what it was before blockStopSignals().
void restoreSignalMask();

/// Waits up to `timeout_ms` for SIGTERM or SIGINT (blocked with blockStopSignals): the signal's number,
/// or 0 when none came.
int waitStopSignal(int timeout_ms);

}  // namespace fidpose::node
