# SPDX-License-Identifier: Apache-2.0
# Host programs: the fidpose CLI and its subcommands (one folder per subcommand, shared helpers in common/).
# Host tools may use OpenCV and throw; `main` turns exceptions into one line and a non-zero exit.

find_package(apriltag CONFIG QUIET)  # Debian's libapriltag-dev ships a CMake config (apriltag::apriltag)
if(NOT TARGET apriltag::apriltag)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
  add_library(apriltag::apriltag ALIAS PkgConfig::APRILTAG)
endif()

find_package(nlohmann_json 3 REQUIRED)  # Debian's nlohmann-json3-dev: the JSON lexer under tools/common

# fidpose_tool_library(NAME name DIR folder [LIBS ...]): the .cpp files of a folder as one static library.
function(fidpose_tool_library)
  cmake_parse_arguments(L "" "NAME;DIR" "LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${L_DIR}/*.cpp)
  add_library(${L_NAME} STATIC ${srcs})
  target_include_directories(${L_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${L_NAME} PRIVATE ${FIDPOSE_WARNINGS})
  target_link_libraries(${L_NAME} PUBLIC ${L_LIBS})
endfunction()

# Shared host helpers (image I/O, JSON, overlays, the detector wrapper, truth matching); also used by the
# CLI tests.
fidpose_tool_library(NAME fidpose_tools_common DIR common
  LIBS fidpose::core fidpose::platform_clock fidpose::platform_files ${OpenCV_LIBS}
  nlohmann_json::nlohmann_json)
fidpose_tool_library(NAME fidpose_tool_detect DIR detect LIBS fidpose_tools_common)
fidpose_tool_library(NAME fidpose_tool_bench DIR bench
  LIBS fidpose_tools_common fidpose_tool_eval apriltag::apriltag opencv_calib3d)
# `fidpose bench --monte-carlo`'s default scene: the bench scenes of the source tree.
target_compile_definitions(fidpose_tool_bench PRIVATE FIDPOSE_BENCH_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/sim/scenes")
fidpose_tool_library(NAME fidpose_tool_demo DIR demo LIBS fidpose_tools_common)
# The demo's default data folder: the repository's test data (tests/data).
target_compile_definitions(fidpose_tool_demo PRIVATE FIDPOSE_DEMO_TESTDATA_DIR="${FIDPOSE_TESTDATA_DIR}")
fidpose_tool_library(NAME fidpose_tool_sim DIR sim LIBS fidpose_tools_common)
fidpose_tool_library(NAME fidpose_tool_eval DIR eval
  LIBS fidpose_tools_common fidpose_tool_sim fidpose_tool_detect fidpose::platform_lcm)
fidpose_tool_library(NAME fidpose_tool_monitor DIR monitor LIBS fidpose_tool_eval fidpose::platform_lcm)
fidpose_tool_library(NAME fidpose_tool_map DIR map
  LIBS fidpose_tools_common fidpose::platform_lcm fidpose::platform_crypto)

add_executable(fidpose fidpose/main.cpp)
target_compile_options(fidpose PRIVATE ${FIDPOSE_WARNINGS})
target_link_libraries(fidpose PRIVATE fidpose_tool_detect fidpose_tool_bench fidpose_tool_demo fidpose_tool_sim
  fidpose_tool_eval fidpose_tool_map fidpose_tool_monitor)
install(TARGETS fidpose RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
