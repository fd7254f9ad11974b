# SPDX-License-Identifier: Apache-2.0
# Integration tests: one folder each, every folder with a CMakeLists.txt is added.
file(GLOB FIDPOSE_INTEGRATION_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FIDPOSE_INTEGRATION_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
