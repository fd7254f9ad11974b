# SPDX-License-Identifier: Apache-2.0
# Frames received as image_t over LCM (fidpose::platform_lcm_capture): a test bench's camera.
if(NOT TARGET fidpose_platform_lcm)
  return()
endif()
add_library(fidpose_platform_lcm_capture lcm_image_source.cpp image_wire.cpp)
add_library(fidpose::platform_lcm_capture ALIAS fidpose_platform_lcm_capture)
set_target_properties(fidpose_platform_lcm_capture PROPERTIES EXPORT_NAME platform_lcm_capture)
target_include_directories(fidpose_platform_lcm_capture PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_lcm_capture
  PUBLIC fidpose::platform_lcm fidpose::camera fidpose::map
  PRIVATE fidpose::platform_clock)
target_compile_options(fidpose_platform_lcm_capture PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
