# SPDX-License-Identifier: Apache-2.0
if(FIDPOSE_CORE_ONLY)
  return()
endif()
# Signed uploads and a store for the map manager's tests, the node's and `fidpose map upload`'s
# (upload_fixture.hpp, found through this folder).
add_library(fidpose_map_upload_fixture STATIC upload_fixture.cpp)
target_include_directories(fidpose_map_upload_fixture PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fidpose_map_upload_fixture PUBLIC fidpose::node_map fidpose::platform_crypto)

# The program the crash test runs and kills: handles a stream of signed uploads on a store.
add_executable(firmware_map_crash_child crash_child.cpp)
target_link_libraries(firmware_map_crash_child PRIVATE fidpose_map_upload_fixture)

fidpose_add_test(NAME test_firmware_map HOST
  SOURCES test_map_manager.cpp test_map_refusals.cpp test_map_protocol.cpp test_map_store.cpp
    test_map_store_faults.cpp test_map_crash.cpp test_map_config_files.cpp
  LIBS fidpose_map_upload_fixture fidpose::platform_store fidpose::platform_clock fidpose_alloc_counter)
target_compile_definitions(test_firmware_map PRIVATE
  FIDPOSE_MAP_CRASH_CHILD="$<TARGET_FILE:firmware_map_crash_child>")
add_dependencies(test_firmware_map firmware_map_crash_child)
