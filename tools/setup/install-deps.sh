#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian (bookworm) package that fidpose's build, tests, demo and benchmarks need.
# Idempotent and non-interactive; runs `apt-get update` once per invocation, and only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libeigen3-dev catch2
  libopencv-dev libopencv-contrib-dev libapriltag-dev
  libceres-dev
  liblcm-dev liblcm-bin
  libcamera-dev libssl-dev
  # Cross build of the core: the compiler pulls in the target's libc and libstdc++ under
  # /usr/aarch64-linux-gnu; qemu-user-static gives /usr/bin/qemu-aarch64-static, which the toolchain file
  # calls explicitly (with -L /usr/aarch64-linux-gnu), so no binfmt_misc registration is needed.
  g++-aarch64-linux-gnu qemu-user-static
  iproute2 util-linux
  # A compiler cache shared by every clone (CMakeLists.txt), and the fuzzers' compiler and runtime.
  ccache clang-15 libfuzzer-15-dev nlohmann-json3-dev
  libyaml-dev libyaml-dev:arm64
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# The cross build takes target libraries from Debian's arm64 packages, installed multiarch.
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  "${sudo_cmd[@]}" dpkg --add-architecture arm64
fi
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
