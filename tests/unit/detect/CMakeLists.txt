# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_detect_stages SOURCES test_stages.cpp LIBS fidpose::detect fidpose_render_fixture)
fidpose_add_test(NAME test_detect_fixed_memory SOURCES test_fixed_memory.cpp
  LIBS fidpose::detect fidpose_render_fixture fidpose_alloc_counter)
fidpose_add_test(NAME test_detect_synthetic NATIVE SOURCES test_synthetic.cpp LIBS fidpose::detect fidpose_render_fixture)
fidpose_add_test(NAME test_detect_images HOST SOURCES test_images.cpp LIBS fidpose::detect ${OpenCV_LIBS} opencv_calib3d)
fidpose_add_test(NAME test_detect_distortion NATIVE SOURCES test_distortion.cpp
  LIBS fidpose::detect fidpose::estimate fidpose_render_fixture)
fidpose_add_test(NAME test_detect_roi SOURCES test_roi.cpp LIBS fidpose::detect fidpose_render_fixture fidpose_alloc_counter)
if(TARGET test_detect_images)
  # GCC 12 at -O1 warns falsely inside libstdc++'s <regex> (std::function in its automaton's states).
  target_compile_options(test_detect_images PRIVATE -Wno-maybe-uninitialized)
endif()
fidpose_add_test(NAME test_detect_steep NATIVE SOURCES test_steep_markers.cpp LIBS fidpose::detect fidpose::scenario)
