# SPDX-License-Identifier: Apache-2.0
# libfidpose, the core: standard library + Eigen, and libyaml under the text module; no OS calls, no
# threads, no I/O.
# One static library per module (a folder each); fidpose::core links them all.

# fidpose_core_module(NAME name SOURCES ... [DEPS ...])
function(fidpose_core_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target fidpose_${M_NAME})
  if(NOT M_SOURCES)  # a header-only module
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} STATIC ${M_SOURCES})
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
  endif()
  add_library(fidpose::${M_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fidpose>)
  target_link_libraries(${target} ${scope} Eigen3::Eigen ${M_DEPS})
  install(TARGETS ${target} EXPORT fidposeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Sources of each module: every .cpp in its folder.
function(fidpose_module_sources out dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  set(${out} ${srcs} PARENT_SCOPE)
endfunction()

fidpose_module_sources(BASE_SRC core)
fidpose_module_sources(IMAGE_SRC image)
fidpose_core_module(NAME base SOURCES ${BASE_SRC} ${IMAGE_SRC})

# libyaml (Debian's libyaml-dev; for the cross build its arm64 package, multiarch, whose library lies
# outside the cross sysroot: toolchains/aarch64-linux-gnu.cmake names the folder). yaml.h is
# architecture independent.
if(FIDPOSE_CROSS_MULTIARCH_LIBDIR)
  find_library(FIDPOSE_YAML_LIBRARY NAMES yaml PATHS ${FIDPOSE_CROSS_MULTIARCH_LIBDIR}
    NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
else()
  find_library(FIDPOSE_YAML_LIBRARY NAMES yaml)
endif()
if(NOT FIDPOSE_YAML_LIBRARY)
  message(FATAL_ERROR "libyaml not found: install libyaml-dev (tools/setup/install-deps.sh)")
endif()
fidpose_module_sources(TEXT_SRC text)
fidpose_core_module(NAME text SOURCES ${TEXT_SRC} DEPS fidpose::base ${FIDPOSE_YAML_LIBRARY})

fidpose_module_sources(DICT_SRC dict)
fidpose_core_module(NAME dict SOURCES ${DICT_SRC} DEPS fidpose::base)

fidpose_module_sources(CAMERA_SRC camera)
fidpose_core_module(NAME camera SOURCES ${CAMERA_SRC} DEPS fidpose::base fidpose::text)

fidpose_module_sources(DOTS_SRC dots)
fidpose_core_module(NAME dots SOURCES ${DOTS_SRC} DEPS fidpose::base)

fidpose_module_sources(SIM_SRC sim)
fidpose_core_module(NAME sim SOURCES ${SIM_SRC} DEPS fidpose::camera fidpose::dict fidpose::dots fidpose::geometry)

fidpose_module_sources(DETECT_SRC detect)
fidpose_core_module(NAME detect SOURCES ${DETECT_SRC} DEPS fidpose::camera fidpose::dict fidpose::dots)
if(FIDPOSE_FUZZ)
  # The side and corner fits are floating-point arithmetic over pixel loops: tracing their integer
  # comparisons (libFuzzer's trace-cmp) guides no mutation and took 40 % of the detector target's time.
  set_source_files_properties(detect/edge_refine.cpp detect/corner_refine.cpp PROPERTIES
    COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
endif()

fidpose_module_sources(GEOMETRY_SRC geometry)
fidpose_core_module(NAME geometry SOURCES ${GEOMETRY_SRC})

fidpose_module_sources(POSE_SRC pose)
fidpose_core_module(NAME pose SOURCES ${POSE_SRC} DEPS fidpose::base fidpose::geometry)

fidpose_module_sources(MAP_SRC map)
fidpose_core_module(NAME map SOURCES ${MAP_SRC} DEPS fidpose::dict fidpose::dots fidpose::text)

fidpose_module_sources(ESTIMATE_SRC estimate)
fidpose_core_module(NAME estimate SOURCES ${ESTIMATE_SRC}
  DEPS fidpose::camera fidpose::geometry fidpose::pose fidpose::detect fidpose::map)

fidpose_module_sources(SCENARIO_SRC scenario)
fidpose_core_module(NAME scenario SOURCES ${SCENARIO_SRC} DEPS fidpose::sim fidpose::map fidpose::geometry fidpose::text)

fidpose_module_sources(METROLOGY_SRC metrology)
fidpose_core_module(NAME metrology SOURCES ${METROLOGY_SRC} DEPS fidpose::geometry)

fidpose_module_sources(TRACK_SRC track)
fidpose_core_module(NAME track SOURCES ${TRACK_SRC} DEPS fidpose::estimate fidpose::map fidpose::geometry)

add_library(fidpose_core INTERFACE)
add_library(fidpose::core ALIAS fidpose_core)
set_target_properties(fidpose_core PROPERTIES EXPORT_NAME core)
target_link_libraries(fidpose_core INTERFACE fidpose::base fidpose::text fidpose::dict fidpose::dots fidpose::camera fidpose::sim fidpose::detect
  fidpose::geometry fidpose::pose)
target_link_libraries(fidpose_core INTERFACE fidpose::map fidpose::estimate fidpose::scenario fidpose::metrology fidpose::track)
install(TARGETS fidpose_core EXPORT fidposeTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fidpose
  FILES_MATCHING PATTERN "*.hpp")
