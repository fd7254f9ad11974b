# SPDX-License-Identifier: Apache-2.0
# libcamera capture (fidpose::platform_libcamera), only where libcamera's development files are found
# (Debian: libcamera-dev). The format rules (grey_format.cpp) are pure and tested without a camera.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FIDPOSE_LIBCAMERA QUIET IMPORTED_TARGET libcamera)
endif()
if(NOT FIDPOSE_LIBCAMERA_FOUND)
  message(STATUS "libcamera not found: the libcamera capture backend is not built")
  return()
endif()
add_library(fidpose_platform_libcamera libcamera_source.cpp grey_format.cpp libcamera_config_rules.cpp)
add_library(fidpose::platform_libcamera ALIAS fidpose_platform_libcamera)
set_target_properties(fidpose_platform_libcamera PROPERTIES EXPORT_NAME platform_libcamera)
target_include_directories(fidpose_platform_libcamera PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_libcamera
  PUBLIC fidpose::base fidpose::camera fidpose::map
  PRIVATE PkgConfig::FIDPOSE_LIBCAMERA fidpose::platform_clock)
target_compile_options(fidpose_platform_libcamera PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
