# The onboard program fidpose-node (composition root, config, main loop, map manager) is built here.
# It links only the core, the platform adapters, LCM and what the kernel gives; see firmware/README.md.
foreach(dir map node)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
