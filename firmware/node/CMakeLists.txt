# SPDX-License-Identifier: Apache-2.0
# fidpose-node: the onboard program (DESIGN.md "Data flow on the target", firmware/README.md).
#
# fidpose_node_base: config, frame ring, pipeline threads, statistics, real-time settings; it needs only the
# core, the platform's files/clock/LCM names, so its tests build in every host configuration.
# fidpose_node_app and the fidpose-node program add the frame processing (detector, tracker, map manager),
# the LCM link and the frame sources.
if(FIDPOSE_CORE_ONLY)
  return()
endif()
find_package(Threads REQUIRED)

add_library(fidpose_node_base STATIC
  node_config.cpp frame_ring.cpp frame_time.cpp node_stats.cpp realtime.cpp pipeline.cpp
  stop_signals.cpp)
add_library(fidpose::node_base ALIAS fidpose_node_base)
target_include_directories(fidpose_node_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_node_base PUBLIC fidpose::core fidpose::platform_files fidpose::platform_clock
  fidpose::platform_lcm Threads::Threads)
target_compile_options(fidpose_node_base PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)

# The frame processing, the LCM link and the composition root, with the tracker and the map manager
# (firmware/map, configured before this directory). The capture backends that were built are compiled in;
# the others refuse with a clear error at start.
add_library(fidpose_node_app STATIC config_check.cpp lcm_link.cpp messages.cpp pose_processor.cpp node_app.cpp)
add_library(fidpose::node_app ALIAS fidpose_node_app)
target_link_libraries(fidpose_node_app PUBLIC fidpose::node_base fidpose::platform_lcm fidpose::node_map)
target_compile_options(fidpose_node_app PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
foreach(backend V4L2:fidpose_platform_v4l2 LIBCAMERA:fidpose_platform_libcamera SIM:fidpose_platform_sim_capture
    LCM_IMAGE:fidpose_platform_lcm_capture)
  string(REPLACE ":" ";" parts ${backend})
  list(GET parts 0 name)
  list(GET parts 1 target)
  if(TARGET ${target})
    target_link_libraries(fidpose_node_app PUBLIC ${target})
    target_compile_definitions(fidpose_node_app PRIVATE FIDPOSE_NODE_HAS_${name}=1)
  endif()
endforeach()

add_executable(fidpose-node main.cpp)
target_link_libraries(fidpose-node PRIVATE fidpose::node_app)
target_compile_options(fidpose-node PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
install(TARGETS fidpose-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/firmware/systemd/fidpose-node.service
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/systemd/system)
