# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(fidpose VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# The frame path relies on the compiler's loop vectoriser (per-pixel loops over bytes): -O3 for optimised
# builds. No -march: the same binary must run on any x86-64 / armv8-a.
# The sanitizer build is the slowest phase of the test run to compile: -O1 (the sanitizers' own advice, and
# half the compile time of -O3) with line tables only (-g1, enough for their stack traces). (-O2 is not an
# option: GCC 12 then reports false array-bounds errors inside std::sort on small fixed arrays.)
if(FIDPOSE_SANITIZE)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG" CACHE STRING "Flags for RelWithDebInfo" FORCE)
else()
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG" CACHE STRING "Flags for RelWithDebInfo" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG" CACHE STRING "Flags for Release" FORCE)

# What to build. A cross build of the core leaves the host-only parts (OpenCV, Ceres, LCM) out.
option(FIDPOSE_CORE_ONLY "Build only the core library and its unit tests (cross builds)" OFF)
option(FIDPOSE_BUILD_TESTS "Build the tests" ON)
option(FIDPOSE_WERROR "Treat warnings as errors in every target" ON)
set(FIDPOSE_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(FIDPOSE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; the fuzz preset)" OFF)
# The test data (tests/data/README.md): in the repository. (A plain variable: it also shadows the cache
# entry that build folders configured before the data moved in still hold.)
set(FIDPOSE_TESTDATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tests/data")

include(GNUInstallDirs)

# A compiler cache when there is one (Debian's ccache): CI and every clone share one cache outside the
# tree (ccache's default folder), and CCACHE_BASEDIR makes the paths it hashes relative to the source tree,
# so that a fresh clone in another folder hits what an earlier one compiled. FIDPOSE_CCACHE=OFF turns it off.
option(FIDPOSE_CCACHE "Compile through ccache when it is installed" ON)
find_program(FIDPOSE_CCACHE_PROGRAM ccache)
if(FIDPOSE_CCACHE AND FIDPOSE_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
    CCACHE_NOHASHDIR=true CCACHE_MAXSIZE=8G ${FIDPOSE_CCACHE_PROGRAM})
endif()


set(FIDPOSE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Warnings are errors in every target of the project (each target chooses which warnings it turns on).
if(FIDPOSE_WERROR)
  add_compile_options(-Werror)
endif()

# Hardening of every program and library, host and cross (tests/hardening checks the built binaries):
# stack protector and stack-clash probes, full RELRO (-z now), PIE, and the architecture's control-flow
# protection (Intel CET: IBT + shadow stack; Arm: PAC + BTI). _FORTIFY_SOURCE needs the optimiser, so not
# in Debug (-O0) builds; nor under the sanitizers, which check the same accesses more precisely and whose
# interceptors the fortified _chk entry points would bypass.
include(CheckPIESupported)
check_pie_supported(LANGUAGES CXX)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fstack-protector-strong -fstack-clash-protection)
if(NOT FIDPOSE_SANITIZE AND NOT FIDPOSE_FUZZ)
  add_compile_options($<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-U_FORTIFY_SOURCE>
    $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-D_FORTIFY_SOURCE=2>)
endif()
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  add_compile_options(-fcf-protection=full)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  add_compile_options(-mbranch-protection=standard)
endif()
add_link_options(-Wl,-z,relro,-z,now)

if(FIDPOSE_SANITIZE)
  add_compile_options(-fsanitize=${FIDPOSE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FIDPOSE_SANITIZE})
endif()
# The fuzz build (tests/fuzz): every object carries libFuzzer's coverage instrumentation; the fuzz
# targets link libFuzzer itself.
if(FIDPOSE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FIDPOSE_FUZZ needs clang with libFuzzer (the fuzz preset: clang++-15, Debian's "
      "clang-15 and libfuzzer-15-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(src)
if(NOT FIDPOSE_CORE_ONLY)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio aruco)
  add_subdirectory(platform)
  add_subdirectory(firmware)
  add_subdirectory(tools)
endif()

if(FIDPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# An exported package: find_package(fidpose) gives fidpose::core.
include(CMakePackageConfigHelpers)
install(EXPORT fidposeTargets NAMESPACE fidpose:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fidpose)
configure_package_config_file(src/fidposeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fidposeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fidpose)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fidposeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fidposeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fidposeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fidpose)
