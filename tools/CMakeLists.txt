# SPDX-License-Identifier: Apache-2.0
# Host programs: the fidpose CLI and its subcommands (one folder per subcommand, shared parts in common/).
# Host tools may use OpenCV and throw; `main` turns exceptions into one line and a non-zero exit.

find_package(apriltag CONFIG QUIET)  # Debian's libapriltag-dev ships a CMake config (apriltag::apriltag)
if(NOT TARGET apriltag::apriltag)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
  add_library(apriltag::apriltag ALIAS PkgConfig::APRILTAG)
endif()

find_package(nlohmann_json 3 REQUIRED)  # Debian's nlohmann-json3-dev: the JSON lexer under tools/common

# fidpose_tool_library(NAME name DIRS folder... [LIBS ...]): the .cpp files of the folders as one static library.
function(fidpose_tool_library)
  cmake_parse_arguments(L "" "NAME" "DIRS;LIBS" ${ARGN})
  set(srcs)
  foreach(dir ${L_DIRS})
    file(GLOB dir_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND srcs ${dir_srcs})
  endforeach()
  add_library(${L_NAME} STATIC ${srcs})
  target_include_directories(${L_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${L_NAME} PRIVATE ${FIDPOSE_WARNINGS})
  target_link_libraries(${L_NAME} PUBLIC ${L_LIBS})
endfunction()

# Each subcommand folder is a leaf: it includes the core, the platform and tools/common, never another
# subcommand's folder. Whatever two subcommands use lives in common/, by what it is (each group includes
# only the groups above it):
#   common/cli/         the command line: Subcommand, argument parsing, ToolError, dictionary names, stderr
#   common/io/          files the tools read and write: images, camera, map and truth files, JSON, the
#                       `detect` pose log, LCM logs
#   common/pipeline/    the stages the tools run: the host detector, the pose stage, synthetic frames and
#                       scenes rendered with their truth, detections matched with the truth, overlays,
#                       Monte Carlo runs
#   common/evaluation/  poses against the truth: per frame (eval_frames) and a node's poses from an LCM log
#                       or live, paired with the truth of a looping scene (lcm_log_poses, lcm_log_truth)
# One library for the four (also used by the CLI tests).
fidpose_tool_library(NAME fidpose_tools_common DIRS common/cli common/io common/pipeline common/evaluation
  LIBS fidpose::core fidpose::platform_clock fidpose::platform_files fidpose::platform_lcm ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json)
# common/chain/: an image formation that shares no code with src/sim (OpenCV: warps, PSFs, demosaic, JPEG)
# and the honesty matrix run on it (tests/unit/estimate/test_imaging_chains.cpp, `fidpose bench --chains`).
fidpose_tool_library(NAME fidpose_tools_chain DIRS common/chain
  LIBS fidpose_tools_common opencv_aruco opencv_calib3d opencv_imgcodecs opencv_imgproc)
fidpose_tool_library(NAME fidpose_tool_detect DIRS detect LIBS fidpose_tools_common)
fidpose_tool_library(NAME fidpose_tool_bench DIRS bench
  LIBS fidpose_tools_common fidpose_tools_chain apriltag::apriltag opencv_calib3d)
# `fidpose bench --monte-carlo`'s default scene: the bench scenes of the source tree.
target_compile_definitions(fidpose_tool_bench PRIVATE FIDPOSE_BENCH_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/sim/scenes")
fidpose_tool_library(NAME fidpose_tool_demo DIRS demo LIBS fidpose_tools_common)
# The demo's default data folder: the repository's test data (tests/data).
target_compile_definitions(fidpose_tool_demo PRIVATE FIDPOSE_DEMO_TESTDATA_DIR="${FIDPOSE_TESTDATA_DIR}")
fidpose_tool_library(NAME fidpose_tool_sim DIRS sim LIBS fidpose_tools_common)
fidpose_tool_library(NAME fidpose_tool_eval DIRS eval LIBS fidpose_tools_common)
fidpose_tool_library(NAME fidpose_tool_monitor DIRS monitor LIBS fidpose_tools_common fidpose::platform_lcm)
fidpose_tool_library(NAME fidpose_tool_map DIRS map
  LIBS fidpose_tools_common fidpose::platform_lcm fidpose::platform_crypto)

add_executable(fidpose fidpose/main.cpp)
target_compile_options(fidpose PRIVATE ${FIDPOSE_WARNINGS})
target_link_libraries(fidpose PRIVATE fidpose_tool_detect fidpose_tool_bench fidpose_tool_demo fidpose_tool_sim
  fidpose_tool_eval fidpose_tool_map fidpose_tool_monitor)
install(TARGETS fidpose RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
