# SPDX-License-Identifier: Apache-2.0
if(TARGET fidpose_platform_libcamera)
  fidpose_add_test(NAME test_platform_libcamera HOST
    SOURCES test_libcamera_source.cpp
    LIBS fidpose::platform_libcamera)
endif()
