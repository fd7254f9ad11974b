# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_platform_sim_capture HOST
  SOURCES test_sim_source.cpp
  LIBS fidpose::platform_sim_capture fidpose::platform_clock fidpose_alloc_counter)
