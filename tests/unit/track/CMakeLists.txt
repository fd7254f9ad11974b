# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_track SOURCES test_motion_model.cpp test_tracker_states.cpp LIBS fidpose::track fidpose_render_fixture)
fidpose_add_test(NAME test_track_accuracy SOURCES test_tracker_accuracy.cpp LIBS fidpose::track fidpose_render_fixture STATISTICAL)
fidpose_add_test(NAME test_track_alloc SOURCES test_tracker_alloc.cpp LIBS fidpose::track fidpose_render_fixture fidpose_alloc_counter)
fidpose_add_test(NAME test_track_rendered SOURCES test_tracker_rendered.cpp
  LIBS fidpose::track fidpose::scenario fidpose::detect fidpose_render_fixture STATISTICAL)
if(TARGET test_track_rendered)
endif()
