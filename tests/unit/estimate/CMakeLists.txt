# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_estimate SOURCES test_marker_pose.cpp test_target_pose.cpp LIBS fidpose::estimate fidpose_render_fixture)
fidpose_add_test(NAME test_pose_honesty SOURCES test_pose_honesty.cpp LIBS fidpose::estimate fidpose_render_fixture STATISTICAL)
if(TARGET test_pose_honesty)
  # Its scoring is the imaging-chain harness's (tools/common/chain/pose_score.hpp, header only, core types).
  target_include_directories(test_pose_honesty PRIVATE ${PROJECT_SOURCE_DIR})
endif()
fidpose_add_test(NAME test_imaging_chains SOURCES test_imaging_chains.cpp LIBS fidpose::estimate fidpose_tools_chain fidpose_render_fixture HOST STATISTICAL)
