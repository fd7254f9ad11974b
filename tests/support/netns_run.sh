#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a command in a private network namespace whose loopback carries multicast, so tests that use LCM's
# UDP multicast neither leave the machine nor hear other runs:
#
#   bash tests/support/netns_run.sh CMD [ARGS...]
#
# As root the namespace is made with `unshare -n`, otherwise with a user namespace (`unshare -rn`). Inside,
# lo is brought up with multicast on and 224.0.0.0/4 routed to it. The command's exit status is returned.
# When no namespace can be made (no unshare or ip, or the kernel or a container refuses), it prints why
# and exits with 77, which the tests map to a skip (ctest's SKIP_RETURN_CODE).
set -u
readonly skip_code=77

if [ $# -eq 0 ]; then
  echo "netns_run.sh: usage: netns_run.sh CMD [ARGS...]" >&2
  exit 2
fi

if [ "${FIDPOSE_NETNS_INSIDE:-}" = 1 ]; then
  # Second stage, inside the new namespace: set up loopback multicast, then become the command.
  if ! err=$({ ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo; } 2>&1); then
    echo "netns_run.sh: skipped: cannot set up loopback multicast in the namespace: $err" >&2
    exit $skip_code
  fi
  unset FIDPOSE_NETNS_INSIDE
  exec "$@"
fi

for tool in unshare ip; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "netns_run.sh: skipped: '$tool' is not installed (util-linux, iproute2)" >&2
    exit $skip_code
  fi
done

if [ "$(id -u)" = 0 ]; then
  flags=(-n)
else
  flags=(-r -n)
fi
# Probe first, so a refusal (no CAP_SYS_ADMIN, user namespaces disabled) is told apart from the command's
# own failure.
if ! probe=$(unshare "${flags[@]}" true 2>&1); then
  echo "netns_run.sh: skipped: cannot create a network namespace (unshare ${flags[*]}): $probe" >&2
  exit $skip_code
fi
FIDPOSE_NETNS_INSIDE=1 exec unshare "${flags[@]}" bash "${BASH_SOURCE[0]}" "$@"
