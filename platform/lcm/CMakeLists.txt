# SPDX-License-Identifier: Apache-2.0
# The LCM interface of the node (DESIGN.md, "LCM interface"): the message types of package fidpose, generated
# from types/*.lcm by lcm-gen at build time, and fidpose::platform_lcm (channel names, fixed-buffer encoding,
# size-checked decoding). Host and node builds only: the core-only cross build leaves LCM out.
if(FIDPOSE_CORE_ONLY)
  return()
endif()

# Upstream LCM installs a CMake package (lcm::lcm). Debian's liblcm-dev ships only a pkg-config file, whose
# "Requires: glib-2.0" would pull in glib's development package although no LCM header includes glib; so the
# header and the library are looked up directly.
find_package(lcm CONFIG QUIET)
if(TARGET lcm::lcm)
  set(FIDPOSE_LCM_LIBRARY lcm::lcm)
else()
  find_path(FIDPOSE_LCM_INCLUDE_DIR lcm/lcm_coretypes.h)
  find_library(FIDPOSE_LCM_SHARED_LIBRARY lcm)
  if(NOT FIDPOSE_LCM_INCLUDE_DIR OR NOT FIDPOSE_LCM_SHARED_LIBRARY)
    message(FATAL_ERROR "LCM not found (Debian: liblcm-dev liblcm-bin, installed by "
      "tools/setup/install-deps.sh); or configure with -DFIDPOSE_CORE_ONLY=ON")
  endif()
  add_library(fidpose_lcm_imported UNKNOWN IMPORTED)
  set_target_properties(fidpose_lcm_imported PROPERTIES IMPORTED_LOCATION ${FIDPOSE_LCM_SHARED_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${FIDPOSE_LCM_INCLUDE_DIR})
  set(FIDPOSE_LCM_LIBRARY fidpose_lcm_imported)
endif()
find_program(FIDPOSE_LCM_GEN lcm-gen)
if(NOT FIDPOSE_LCM_GEN)
  message(FATAL_ERROR "lcm-gen not found (Debian: liblcm-bin, installed by tools/setup/install-deps.sh)")
endif()

# fidpose_lcm_cpp_types(TARGET name PACKAGE package SOURCES file.lcm...)
# Generates C++ headers from the .lcm files into the build tree (<binary dir>/lcmgen/<package>/<type>.hpp) and
# makes TARGET an INTERFACE library whose users include "<package>/<type>.hpp". Each .lcm file holds one
# struct named like the file (pose_t.lcm declares pose_t). Editing a .lcm file regenerates the headers.
function(fidpose_lcm_cpp_types)
  cmake_parse_arguments(G "" "TARGET;PACKAGE" "SOURCES" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
  set(headers)
  set(sources)
  foreach(src ${G_SOURCES})
    get_filename_component(abs ${src} ABSOLUTE)
    get_filename_component(type ${src} NAME_WE)
    list(APPEND sources ${abs})
    list(APPEND headers ${out_dir}/${G_PACKAGE}/${type}.hpp)
  endforeach()
  add_custom_command(OUTPUT ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${FIDPOSE_LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${out_dir} ${sources}
    DEPENDS ${sources} ${FIDPOSE_LCM_GEN}
    COMMENT "Generating the C++ LCM types of package ${G_PACKAGE}"
    VERBATIM)
  add_custom_target(${G_TARGET}_generate DEPENDS ${headers})
  add_library(${G_TARGET} INTERFACE)
  add_dependencies(${G_TARGET} ${G_TARGET}_generate)
  # SYSTEM: the generated code is not ours to keep free of -Wconversion and friends.
  target_include_directories(${G_TARGET} SYSTEM INTERFACE $<BUILD_INTERFACE:${out_dir}>)
  target_link_libraries(${G_TARGET} INTERFACE ${FIDPOSE_LCM_LIBRARY})
endfunction()

file(GLOB FIDPOSE_LCM_TYPE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/types/*.lcm)
fidpose_lcm_cpp_types(TARGET fidpose_platform_lcm_types PACKAGE fidpose SOURCES ${FIDPOSE_LCM_TYPE_FILES})
add_library(fidpose::platform_lcm_types ALIAS fidpose_platform_lcm_types)
set_target_properties(fidpose_platform_lcm_types PROPERTIES EXPORT_NAME platform_lcm_types)

add_library(fidpose_platform_lcm channels.cpp map_messages.cpp message_rules.cpp)
add_library(fidpose::platform_lcm ALIAS fidpose_platform_lcm)
set_target_properties(fidpose_platform_lcm PROPERTIES EXPORT_NAME platform_lcm)
target_include_directories(fidpose_platform_lcm PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_lcm
  PUBLIC fidpose::platform_lcm_types fidpose::base ${FIDPOSE_LCM_LIBRARY})
target_compile_options(fidpose_platform_lcm PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
