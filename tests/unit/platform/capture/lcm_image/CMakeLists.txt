# SPDX-License-Identifier: Apache-2.0
if(TARGET fidpose_platform_lcm_capture)
  fidpose_add_test(NAME test_platform_lcm_capture HOST
    SOURCES test_lcm_image_source.cpp
    LIBS fidpose::platform_lcm_capture fidpose_alloc_counter)
endif()
