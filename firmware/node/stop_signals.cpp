// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/stop_signals.hpp"

#include <pthread.h>
#include <signal.h>

#include <ctime>

namespace fidpose::node {

namespace {

sigset_t stopSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

sigset_t g_previous_mask;
bool g_saved = false;

}  // namespace

bool blockStopSignals() {
  const sigset_t set = stopSet();
  sigset_t previous;
  if (pthread_sigmask(SIG_BLOCK, &set, &previous) != 0) return false;
  if (!g_saved) {
    g_previous_mask = previous;
    g_saved = true;
  }
  return true;
}

void restoreSignalMask() {
  if (!g_saved) return;
  pthread_sigmask(SIG_SETMASK, &g_previous_mask, nullptr);
  g_saved = false;
}

int waitStopSignal(int timeout_ms) {
  const sigset_t set = stopSet();
  timespec timeout{};
  timeout.tv_sec = timeout_ms / 1000;
  timeout.tv_nsec = static_cast<long>(timeout_ms % 1000) * 1'000'000L;
  const int sig = sigtimedwait(&set, nullptr, &timeout);
  return sig > 0 ? sig : 0;
}

}  // namespace fidpose::node
