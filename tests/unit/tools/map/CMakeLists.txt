# SPDX-License-Identifier: Apache-2.0
# `fidpose map upload`: messages the node accepts, argument errors, the LCM round trip (ttl=0).
if(NOT TARGET fidpose_map_upload_fixture)
  return()
endif()
fidpose_add_test(NAME test_map_upload_tool HOST SOURCES test_map_upload_tool.cpp test_map_upload_round_trip.cpp
  LIBS fidpose_tool_map fidpose_map_upload_fixture)
