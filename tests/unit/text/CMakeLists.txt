# SPDX-License-Identifier: Apache-2.0
# The text module: the YAML reader, the number rule and the field reader (core only: also run in the
# aarch64 cross build).
fidpose_add_test(NAME test_text SOURCES test_yaml.cpp test_numbers.cpp test_fields.cpp test_file_name.cpp
  LIBS fidpose::text)

# Every YAML file of the repository and its test data, read by the reader and by OpenCV's FileStorage
# (a parser that shares nothing with libyaml), compared value by value.
fidpose_add_test(NAME test_text_files HOST SOURCES test_yaml_files.cpp LIBS fidpose::text ${OpenCV_LIBS})
