# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_scenario
  SOURCES test_scene_file.cpp test_scene_frames.cpp test_scene_limits.cpp
  LIBS fidpose::scenario fidpose_alloc_counter)
