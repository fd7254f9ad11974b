# SPDX-License-Identifier: Apache-2.0
# V4L2 capture (fidpose::platform_v4l2): a /dev/video* device streamed through mmap buffers, behind
# platform/capture/frame_source.hpp. Every kernel call goes through the V4l2Syscalls seam so the tests can
# run the adapter against a fake device.
add_library(fidpose_platform_v4l2
  v4l2_syscalls.cpp
  v4l2_pixel_formats.cpp
  v4l2_negotiation.cpp
  v4l2_controls.cpp
  v4l2_source.cpp
  v4l2_source_setup.cpp
  v4l2_open.cpp)
add_library(fidpose::platform_v4l2 ALIAS fidpose_platform_v4l2)
set_target_properties(fidpose_platform_v4l2 PROPERTIES EXPORT_NAME platform_v4l2)
target_include_directories(fidpose_platform_v4l2 PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_v4l2 PUBLIC fidpose::core PRIVATE fidpose::platform_clock)
target_compile_options(fidpose_platform_v4l2 PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
