# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (the fuzz preset: clang-15 with -fsanitize=fuzzer-no-link,address,undefined on every
# library, -fsanitize=fuzzer on the targets). One program per input parser; tests/fuzz/README.md says
# what each one checks and how to run them (tests/fuzz/run.sh).
if(NOT FIDPOSE_FUZZ)
  return()
endif()

set(FIDPOSE_FUZZ_TARGETS)

# fidpose_add_fuzzer(NAME name SOURCES ... LIBS ...): the program fuzz_<name>, part of fidpose_fuzz_all.
function(fidpose_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${F_NAME})
  add_executable(${target} ${F_SOURCES})
  target_link_libraries(${target} PRIVATE ${F_LIBS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${FIDPOSE_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(FIDPOSE_FUZZ_TARGETS ${FIDPOSE_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

# The map upload handler is fuzzed behind the HMAC: in this build only, verifyMapUpload() accepts any
# signature (platform/crypto/map_upload_signature.cpp). Never defined outside FIDPOSE_FUZZ.
target_compile_definitions(fidpose_platform_crypto PRIVATE FIDPOSE_FUZZ_SKIP_HMAC)

set(tools_dir ${PROJECT_SOURCE_DIR}/tools)
fidpose_add_fuzzer(NAME image_wire SOURCES fuzz_image_wire.cpp LIBS fidpose::platform_lcm_capture)
fidpose_add_fuzzer(NAME lcm_decode SOURCES fuzz_lcm_decode.cpp LIBS fidpose::platform_lcm)
fidpose_add_fuzzer(NAME camera_calibration SOURCES fuzz_camera_calibration.cpp LIBS fidpose::camera)
fidpose_add_fuzzer(NAME marker_map SOURCES fuzz_marker_map.cpp LIBS fidpose::map)
fidpose_add_fuzzer(NAME scene SOURCES fuzz_scene.cpp LIBS fidpose::scenario)
fidpose_add_fuzzer(NAME node_config SOURCES fuzz_node_config.cpp LIBS fidpose::node_base fidpose::node_map)
fidpose_add_fuzzer(NAME map_store SOURCES fuzz_map_store.cpp LIBS fidpose::node_map)
fidpose_add_fuzzer(NAME key_file SOURCES fuzz_key_file.cpp LIBS fidpose::platform_crypto)
# The two tool readers are compiled in (their libraries bring OpenCV-heavy code the readers do not use); the
# LCM log reader wraps LCM's own (platform_lcm brings the library).
fidpose_add_fuzzer(NAME json SOURCES fuzz_json.cpp ${tools_dir}/common/io/json_value.cpp
  LIBS fidpose::platform_files)
fidpose_add_fuzzer(NAME lcm_log SOURCES fuzz_lcm_log.cpp ${tools_dir}/common/io/lcm_log_reader.cpp
  LIBS fidpose::platform_lcm fidpose::platform_files)
fidpose_add_fuzzer(NAME detector SOURCES fuzz_detector.cpp LIBS fidpose::detect)
fidpose_add_fuzzer(NAME v4l2 SOURCES fuzz_v4l2.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/platform/capture/v4l2/fake_v4l2_device.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/platform/capture/v4l2/fake_v4l2_frames.cpp
  LIBS fidpose::platform_v4l2)
target_include_directories(fuzz_v4l2 PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/platform/capture/v4l2)
fidpose_add_fuzzer(NAME map_upload SOURCES fuzz_map_upload.cpp LIBS fidpose::node_map)

# The generator of the binary seeds (make_seeds.sh runs it); an ordinary program.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE fidpose::node_map fidpose::platform_lcm fidpose::map)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})

add_custom_target(fidpose_fuzz_all DEPENDS ${FIDPOSE_FUZZ_TARGETS} fuzz_make_seeds)

# CI's short run: each target a test of its own (ctest --preset fuzz), the budget of run.sh.
foreach(target ${FIDPOSE_FUZZ_TARGETS})
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  add_test(NAME ${target} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --build ${PROJECT_BINARY_DIR} ${name})
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
