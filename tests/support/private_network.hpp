// SPDX-License-Identifier: Apache-2.0
#pragma once

// Moves the calling test process into a network namespace of its own with loopback multicast: the only
// network LCM tests may use (DEVELOPERS.md). tests/support/netns_run.sh does the same for a whole program.

#include <sched.h>

#include <cstdlib>

namespace fidpose::test {

/// Unshares the network namespace once per process (later calls return the first result): loopback up,
/// multicast on, 224.0.0.0/4 routed to it. False when not permitted (needs CAP_SYS_ADMIN) or `ip` fails;
/// the caller then skips with a message.
inline bool enterPrivateNetwork() {
  static const bool ok = [] {
    if (unshare(CLONE_NEWNET) != 0) return false;
    return std::system(
               "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo") == 0;
  }();
  return ok;
}

}  // namespace fidpose::test
