if(NOT TARGET fidpose::node_base)
  return()
endif()
fidpose_add_test(NAME test_firmware_node HOST
  SOURCES test_node_config.cpp test_frame_ring.cpp test_pipeline.cpp test_latency_histogram.cpp
  LIBS fidpose::node_base fidpose_alloc_counter)
target_compile_definitions(test_firmware_node PRIVATE
  FIDPOSE_NODE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/firmware/config")
