# SPDX-License-Identifier: Apache-2.0
if(FIDPOSE_CORE_ONLY)
  return()
endif()
fidpose_add_test(NAME test_platform_store HOST SOURCES test_atomic_file.cpp LIBS fidpose::platform_store)
