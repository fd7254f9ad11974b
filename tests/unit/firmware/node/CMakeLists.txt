# SPDX-License-Identifier: Apache-2.0
if(NOT TARGET fidpose::node_base)
  return()
endif()
fidpose_add_test(NAME test_firmware_node HOST
  SOURCES test_node_config.cpp test_frame_ring.cpp test_pipeline.cpp test_latency_histogram.cpp test_messages.cpp
    test_realtime.cpp test_frame_time.cpp
  LIBS fidpose::node_app fidpose_alloc_counter)
# Joins a private network namespace (unshare) for LCM multicast: its own program.
fidpose_add_test(NAME test_firmware_node_lcm HOST
  SOURCES test_node_lcm.cpp
  LIBS fidpose::node_app fidpose_alloc_counter)
# The whole node on the sim backend (needs the tracker and the sim capture in the tree).
if(TARGET fidpose-node AND TARGET fidpose_platform_sim_capture)
  fidpose_add_test(NAME test_firmware_node_app HOST
    SOURCES test_node_app.cpp
    LIBS fidpose::node_app fidpose_alloc_counter)
endif()
# Map uploads to the running node (needs the map manager's test fixture).
if(TARGET fidpose-node AND TARGET fidpose_platform_sim_capture AND TARGET fidpose_map_upload_fixture)
  fidpose_add_test(NAME test_firmware_node_upload HOST
    SOURCES test_node_upload.cpp
    LIBS fidpose::node_app fidpose_map_upload_fixture)
endif()
# The shipped node-v4l2.yaml on the fake V4L2 kernel (needs the V4L2 backend and the map fixture).
if(TARGET fidpose_platform_v4l2 AND TARGET fidpose_map_upload_fixture)
  set(FAKE_V4L2_DIR ${PROJECT_SOURCE_DIR}/tests/unit/platform/capture/v4l2)
  fidpose_add_test(NAME test_firmware_node_examples HOST
    SOURCES test_node_examples.cpp ${FAKE_V4L2_DIR}/fake_v4l2_device.cpp ${FAKE_V4L2_DIR}/fake_v4l2_frames.cpp
    LIBS fidpose::node_app fidpose::platform_v4l2 fidpose_map_upload_fixture)
  target_include_directories(test_firmware_node_examples PRIVATE ${FAKE_V4L2_DIR})
endif()
