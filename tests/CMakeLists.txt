# SPDX-License-Identifier: Apache-2.0
# Tests: unit tests laid out as the code is (tests/unit/<module>/ for src/<module>/, tests/unit/platform/...,
# tests/unit/firmware/... and tests/unit/tools/... for the layers above), plus robustness and integration tests.
# Tests that need only the core build in every configuration (also cross, run under qemu); tests that need
# OpenCV or other host libraries build only when FIDPOSE_CORE_ONLY is off.
find_package(Catch2 2 REQUIRED)
include(Catch)
if(CMAKE_CROSSCOMPILING AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
  # catch_discover_tests runs each test program at build time, so a cross build needs the emulator.
  message(FATAL_ERROR "Cross-built tests need qemu-aarch64-static (Debian's qemu-user-static, installed by "
    "tools/setup/install-deps.sh); or configure with -DFIDPOSE_BUILD_TESTS=OFF")
endif()

# The repository's paths (support/test_paths.hpp), in one object, so that no other test source carries an
# absolute path and the compiler cache hits across clones.
add_library(fidpose_test_paths STATIC support/test_paths.cpp)
target_include_directories(fidpose_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fidpose_test_paths PRIVATE FIDPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FIDPOSE_TESTDATA_DIR="${FIDPOSE_TESTDATA_DIR}")

add_library(fidpose_test_main STATIC support/catch_main.cpp)
target_link_libraries(fidpose_test_main PUBLIC Catch2::Catch2 fidpose_test_paths)
# Catch's runner is the single largest file of the build (half a minute at -O3 -g); it needs neither.
target_compile_options(fidpose_test_main PRIVATE -O1 -g0)

# Counts heap allocations (operator new and malloc) for the fixed-memory tests.
add_library(fidpose_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(fidpose_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# fidpose_add_test(NAME name SOURCES ... [LIBS ...] [HOST] [NATIVE] [STATISTICAL]); LIBS defaults to
# fidpose::core.
# HOST: needs host libraries (OpenCV, ...). NATIVE: core only, but statistical runs over thousands of
# rendered frames that an emulated cross build would take tens of minutes for; built natively only.
# STATISTICAL: as NATIVE, and left out of the sanitizer build too: accuracy and covariance statistics over
# thousands of frames, whose code paths the unit tests already run under the sanitizers, a few frames each.
#
# On x86-64, test code is compiled at -O1 whatever the build type: the libraries it calls keep the build's
# flags, and the tests spend their time there; -O3 on the test sources only doubled their compile time.
# Not where GCC fuses multiply-adds (aarch64): there the optimisation level changes the rounding, and tests
# that compare the library's bytes with their own reference arithmetic need both compiled alike.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(FIDPOSE_TEST_OPT -O1)
else()
  set(FIDPOSE_TEST_OPT "")
endif()
# GCC 12 reports a false -Wrestrict inside std::string's insert and replace when it inlines them at -O3
# (GCC bug 105329), which is how test code compiles where it keeps the build's flags (aarch64, above); off
# for that test code.
set(FIDPOSE_TEST_WARNINGS -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13 AND NOT FIDPOSE_TEST_OPT)
  list(APPEND FIDPOSE_TEST_WARNINGS -Wno-restrict)
endif()
# The synthetic scenes of the detector, pose and tracker tests, rendered through src/sim: cameras, the
# standard sensor, targets facing the camera, a board on its plate, a renderer with its scene and image.
add_library(fidpose_render_fixture STATIC support/render_fixture.cpp)
target_include_directories(fidpose_render_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fidpose_render_fixture PUBLIC fidpose::sim fidpose::map fidpose_test_paths)
target_compile_options(fidpose_render_fixture PRIVATE ${FIDPOSE_TEST_WARNINGS} ${FIDPOSE_TEST_OPT})

function(fidpose_add_test)
  cmake_parse_arguments(T "HOST;NATIVE;STATISTICAL" "NAME" "SOURCES;LIBS" ${ARGN})
  if((T_HOST AND FIDPOSE_CORE_ONLY) OR ((T_NATIVE OR T_STATISTICAL) AND CMAKE_CROSSCOMPILING)
     OR (T_STATISTICAL AND FIDPOSE_SANITIZE))
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  if(NOT T_LIBS)
    set(T_LIBS fidpose::core)
  endif()
  target_link_libraries(${T_NAME} PRIVATE fidpose_test_main ${T_LIBS})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${T_NAME} PRIVATE ${FIDPOSE_TEST_WARNINGS} ${FIDPOSE_TEST_OPT})
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}:" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(integration)
add_subdirectory(robustness)
# Every folder below unit/ with a CMakeLists.txt, at any depth (unit/platform/capture/v4l2), in path order:
# firmware/map (the upload fixture) before firmware/node and tools/map, which test for it.
file(GLOB_RECURSE FIDPOSE_TEST_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/CMakeLists.txt)
list(SORT FIDPOSE_TEST_LISTS)
foreach(list_file ${FIDPOSE_TEST_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

# The hardening flags, checked on the built programs (readelf); the libFuzzer targets (fuzz preset).
add_subdirectory(hardening)
add_subdirectory(fuzz)

# The ThreadSanitizer build (tsan preset) builds and runs only the tests of the threaded parts: the node
# (pipeline, real-time thread, LCM link, uploads), the map manager and LCM, in-process; and fidpose-node
# itself, which the end-to-end upload and soak tests run as a child (test_node_integration_tsan_node,
# tests/integration/node/CMakeLists.txt: the host-release build's test program and CLI, which are not
# threaded parts, on this build's node). The test preset "tsan" selects the same programs by name, less the
# map crash test (it kills a single-threaded child at random moments and expects a minimum of progress,
# which the child under TSan, several times slower to start, does not make; the sanitize and host builds
# run it).
if(FIDPOSE_SANITIZE STREQUAL "thread")
  set(tsan_targets)
  foreach(target test_firmware_node test_firmware_node_lcm test_firmware_node_app test_firmware_node_upload
      test_firmware_node_examples test_firmware_map test_platform_lcm fidpose-node)
    if(TARGET ${target})
      list(APPEND tsan_targets ${target})
    endif()
  endforeach()
  add_custom_target(fidpose_tsan_tests DEPENDS ${tsan_targets})
endif()
