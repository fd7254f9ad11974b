# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_estimate SOURCES test_marker_pose.cpp test_target_pose.cpp LIBS fidpose::estimate fidpose_render_fixture)
fidpose_add_test(NAME test_pose_honesty SOURCES test_pose_honesty.cpp LIBS fidpose::estimate fidpose_render_fixture STATISTICAL)
fidpose_add_test(NAME test_imaging_chains SOURCES test_imaging_chains.cpp LIBS fidpose::estimate fidpose_imaging_chain fidpose_render_fixture HOST STATISTICAL)
