# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_platform_lcm HOST
  SOURCES test_channels.cpp test_round_trip.cpp test_hostile_input.cpp test_messages.cpp
  LIBS fidpose::platform_lcm)
fidpose_add_test(NAME test_platform_lcm_alloc HOST
  SOURCES test_lcm_alloc.cpp test_messages.cpp
  LIBS fidpose::platform_lcm fidpose_alloc_counter)
