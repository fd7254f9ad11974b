# SPDX-License-Identifier: Apache-2.0
# Dictionary tables and matching (core only: also built and run in the aarch64 cross build).
fidpose_add_test(NAME test_dict
  SOURCES test_dictionary_tables.cpp test_dictionary_matcher.cpp
  LIBS fidpose::dict fidpose_alloc_counter)

# OpenCV-drawn marker images decode to their ids in all four quarter turns (host only).
fidpose_add_test(NAME test_dict_images HOST
  SOURCES test_dictionary_images.cpp
  LIBS fidpose::dict ${OpenCV_LIBS})
