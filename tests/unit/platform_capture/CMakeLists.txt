# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_platform_sim_capture HOST
  SOURCES test_sim_source.cpp
  LIBS fidpose::platform_sim_capture fidpose::platform_clock fidpose_alloc_counter)
if(TARGET fidpose_platform_lcm_capture)
  fidpose_add_test(NAME test_platform_lcm_capture HOST
    SOURCES test_lcm_image_source.cpp
    LIBS fidpose::platform_lcm_capture fidpose_alloc_counter)
endif()
if(TARGET fidpose_platform_libcamera)
  fidpose_add_test(NAME test_platform_libcamera HOST
    SOURCES test_libcamera_source.cpp
    LIBS fidpose::platform_libcamera)
endif()
