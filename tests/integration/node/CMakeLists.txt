# SPDX-License-Identifier: Apache-2.0
# The real fidpose-node end to end (host only). Every test program here runs inside a private network
# namespace with loopback multicast (tests/support/netns_run.sh): LCM traffic stays inside the test, and
# where no namespace can be made the test is reported as skipped (exit 77).
if(FIDPOSE_CORE_ONLY)
  return()
endif()

set(FIDPOSE_NETNS_RUN ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh)

# fidpose_add_netns_test(NAME name COMMAND program [args...] [TIMEOUT seconds]): a ctest running the
# command in its own network namespace; exit code 77 (no namespace here) counts as a skip.
function(fidpose_add_netns_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "COMMAND" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_test(NAME ${T_NAME} COMMAND bash ${FIDPOSE_NETNS_RUN} ${T_COMMAND})
  set_tests_properties(${T_NAME} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${T_TIMEOUT} RUN_SERIAL TRUE)
endfunction()

if(NOT TARGET fidpose-node OR NOT TARGET fidpose)
  # Until the node is part of the tree the tests are reported, and skipped.
  add_test(NAME test_node_integration
    COMMAND bash -c "echo 'node integration tests: no fidpose-node target in this build: skipped'; exit 77")
  set_tests_properties(test_node_integration PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()

add_executable(test_node_integration test_node.cpp test_node_store.cpp test_node_faults.cpp
  test_node_upload_protocol.cpp test_node_examples.cpp test_node_soak.cpp test_node_hostile_files.cpp
  node_harness.cpp)
target_link_libraries(test_node_integration PRIVATE fidpose_test_main fidpose_tool_eval fidpose::platform_lcm
  fidpose_map_upload_fixture fidpose::platform_store fidpose_render_fixture)
target_include_directories(test_node_integration PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_node_integration PRIVATE -Wall -Wextra)
target_compile_definitions(test_node_integration PRIVATE
  FIDPOSE_NODE_BINARY="$<TARGET_FILE:fidpose-node>"
  FIDPOSE_CLI_BINARY="$<TARGET_FILE:fidpose>"
  FIDPOSE_NODE_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(test_node_integration fidpose-node fidpose)
fidpose_add_netns_test(NAME test_node_integration COMMAND $<TARGET_FILE:test_node_integration>)

# The tsan phase (FIDPOSE_SANITIZE=thread): the upload protocol and hostile soak tests of the host-release
# build (FIDPOSE_HOST_TEST_BUILD; its test program and CLI are not built under TSan) run on this build's
# fidpose-node, which halts on the first report (TSAN_OPTIONS below), so a race fails the test. Skipped,
# saying why, when that build is not there (tools/test.sh builds host-release first).
if(FIDPOSE_SANITIZE STREQUAL "thread")
  set(FIDPOSE_HOST_TEST_BUILD "${PROJECT_SOURCE_DIR}/build/host-release" CACHE PATH
    "the host-release build whose node integration tests the tsan phase runs on its own node")
  set(host_tests ${FIDPOSE_HOST_TEST_BUILD}/tests/integration/node/test_node_integration)
  add_test(NAME test_node_integration_tsan_node
    COMMAND bash -c "if [ ! -x '${host_tests}' ]; then echo 'test_node_integration_tsan_node: no host-release build at ${FIDPOSE_HOST_TEST_BUILD} (bash tools/test.sh host-release tsan): skipped'; exit 77; fi; exec bash '${FIDPOSE_NETNS_RUN}' '${host_tests}' '[protocol],[soak]'")
  set_tests_properties(test_node_integration_tsan_node PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200 RUN_SERIAL TRUE
    ENVIRONMENT "FIDPOSE_TEST_NODE_BINARY=$<TARGET_FILE:fidpose-node>;FIDPOSE_SOAK_PHASE_S=10;TSAN_OPTIONS=halt_on_error=1:exitcode=66:second_deadlock_stack=1:history_size=4:suppressions=${PROJECT_SOURCE_DIR}/tests/support/tsan.supp")
endif()
