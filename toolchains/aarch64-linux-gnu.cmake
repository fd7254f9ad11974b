# SPDX-License-Identifier: Apache-2.0
# Cross build for 64-bit Arm single-board computers with Debian's g++-aarch64-linux-gnu.
#
#   cmake --preset aarch64 && cmake --build --preset aarch64 && ctest --preset aarch64
#
# Target libraries (libc, libstdc++, libm) come only from the cross sysroot /usr/aarch64-linux-gnu.
# From the host come only header-only packages whose CMake configs are architecture independent: Eigen
# (/usr/include/eigen3) and Catch2 (/usr/include/catch2). Debian's cross compiler searches the host's
# /usr/include after its own sysroot headers; that directory holds only architecture-independent headers
# on a multiarch system (the architecture-specific ones live in /usr/include/x86_64-linux-gnu, which the
# cross compiler never searches), so nothing of the host's C library leaks in.
#
# Tests run under qemu-aarch64-static (Debian's qemu-user-static), called explicitly through
# CMAKE_CROSSCOMPILING_EMULATOR with `-L <sysroot>` for the target's dynamic loader and libraries, so no
# binfmt_misc registration is needed. ctest and catch_discover_tests both use the emulator.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(FIDPOSE_CROSS_SYSROOT /usr/aarch64-linux-gnu CACHE PATH "Target runtime (libc, libstdc++) for qemu")

find_program(FIDPOSE_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64
  DOC "User-mode emulator that runs the cross-built tests")
if(FIDPOSE_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${FIDPOSE_QEMU_AARCH64} -L ${FIDPOSE_CROSS_SYSROOT})
endif()

# Debian's arm64 packages installed multiarch (dpkg --add-architecture arm64; tools/setup/install-deps.sh
# installs libyaml-dev:arm64) put their libraries here, outside the sysroot; the core's CMake looks for
# libyaml there by name and nowhere else. qemu's -L falls back to the host's folders for the loader's
# search, so the same folder serves the tests at run time.
set(FIDPOSE_CROSS_MULTIARCH_LIBDIR /usr/lib/aarch64-linux-gnu CACHE PATH "Target libraries from arm64 packages")

# Everything is searched for in the cross sysroot only; programs (build tools) on the host only.
set(CMAKE_FIND_ROOT_PATH ${FIDPOSE_CROSS_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# The two header-only host packages, by their config directories (a <Package>_DIR is used as given, not
# re-rooted into the sysroot). Their imported targets carry include directories and nothing to link.
if(NOT DEFINED Eigen3_DIR AND EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
  set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 config (header-only, from the host)")
endif()
if(NOT DEFINED Catch2_DIR AND EXISTS /usr/lib/cmake/Catch2/Catch2Config.cmake)
  set(Catch2_DIR /usr/lib/cmake/Catch2 CACHE PATH "Catch2 config (header-only, from the host)")
endif()
