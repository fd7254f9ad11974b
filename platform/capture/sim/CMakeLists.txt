# SPDX-License-Identifier: Apache-2.0
# The synthetic camera (fidpose::platform_sim_capture): the core renderer on a scene file, or on the scene
# compiled in from default_scene.yaml.
set(FIDPOSE_SIM_SCENE_CPP ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
add_custom_command(OUTPUT ${FIDPOSE_SIM_SCENE_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/default_scene.yaml
    -DOUTPUT=${FIDPOSE_SIM_SCENE_CPP} -DFUNCTION=fidpose::platform::defaultSimSceneText
    -DHEADER=platform/capture/sim/sim_source.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/default_scene.yaml ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the sim capture's default scene"
  VERBATIM)

add_library(fidpose_platform_sim_capture sim_source.cpp ${FIDPOSE_SIM_SCENE_CPP})
add_library(fidpose::platform_sim_capture ALIAS fidpose_platform_sim_capture)
set_target_properties(fidpose_platform_sim_capture PROPERTIES EXPORT_NAME platform_sim_capture)
target_include_directories(fidpose_platform_sim_capture PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_sim_capture
  PUBLIC fidpose::scenario fidpose::camera fidpose::map
  PRIVATE fidpose::platform_files fidpose::platform_clock)
target_compile_options(fidpose_platform_sim_capture PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
