# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_sim
  SOURCES test_coverage.cpp test_renderer.cpp test_sensor_model.cpp test_sensor_rng.cpp test_scene_builder.cpp
          test_supersample.cpp test_trajectory.cpp
  LIBS fidpose::sim)
fidpose_add_test(NAME test_sim_alloc SOURCES test_sim_alloc.cpp LIBS fidpose::sim fidpose_alloc_counter)
