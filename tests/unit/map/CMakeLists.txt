# SPDX-License-Identifier: Apache-2.0
# Marker maps, their YAML format and generated boards (core only: also built and run in the cross build).
fidpose_add_test(NAME test_map
  SOURCES test_marker_map.cpp test_map_yaml.cpp test_map_errors.cpp test_grid_board.cpp
  LIBS fidpose::map fidpose_alloc_counter)
