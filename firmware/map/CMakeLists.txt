# SPDX-License-Identifier: Apache-2.0
# The node's map manager: verifies signed map uploads, persists the accepted map atomically and hands it
# to the frame path (firmware/map/map_manager.hpp).
add_library(fidpose_node_map map_config_files.cpp map_manager.cpp map_store.cpp map_store_files.cpp sequence_floors.cpp upload_map.cpp)
add_library(fidpose::node_map ALIAS fidpose_node_map)
target_include_directories(fidpose_node_map PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_node_map
  PUBLIC fidpose::map fidpose::platform_lcm
  PRIVATE fidpose::platform_crypto fidpose::platform_store fidpose::platform_files fidpose::platform_clock)
target_compile_options(fidpose_node_map PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
