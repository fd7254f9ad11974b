# SPDX-License-Identifier: Apache-2.0
# The fidpose CLI end to end: runs the built binary on real and generated inputs (host only).
if(FIDPOSE_CORE_ONLY OR NOT TARGET fidpose)
  return()
endif()
fidpose_add_test(NAME test_cli HOST
  SOURCES
    cli_runner.cpp
    test_cli_bench.cpp
    test_cli_detect.cpp
    test_cli_errors.cpp
    test_cli_hostile_detect.cpp
    test_cli_hostile_eval.cpp
    test_cli_hostile_files.cpp
    test_cli_hostile_sim.cpp
    test_cli_pose.cpp
  LIBS fidpose_tools_common ${OpenCV_LIBS})
add_dependencies(test_cli fidpose)
target_compile_definitions(test_cli PRIVATE
  FIDPOSE_CLI_BINARY="$<TARGET_FILE:fidpose>"
  FIDPOSE_CLI_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")

# Every reader over the hostile corpus (tests/data/hostile/): the fidpose CLI's and the node's.
if(TARGET fidpose-node)
  fidpose_add_test(NAME test_cli_hostile HOST SOURCES cli_runner.cpp test_cli_hostile_corpus.cpp
    LIBS fidpose_tools_common ${OpenCV_LIBS})
  add_dependencies(test_cli_hostile fidpose fidpose-node)
  target_compile_definitions(test_cli_hostile PRIVATE
    FIDPOSE_CLI_BINARY="$<TARGET_FILE:fidpose>"
    FIDPOSE_NODE_BINARY="$<TARGET_FILE:fidpose-node>"
    FIDPOSE_CLI_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch_hostile")
endif()
