# SPDX-License-Identifier: Apache-2.0
# File reading and the calibration loader of the platform layer (host build: platform/ is not cross-built).
fidpose_add_test(NAME test_platform_files HOST SOURCES test_text_file.cpp test_camera_calibration_file.cpp
  LIBS fidpose::platform_files)
