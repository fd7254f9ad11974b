# SPDX-License-Identifier: Apache-2.0
# Robustness: thousands of degenerate, extreme and random images through the detector. Core only (no
# OpenCV), so it also runs in the cross build under qemu; run it under the sanitize preset for ASan/UBSan.
fidpose_add_test(NAME test_robustness
  SOURCES inputs_test.cpp content_test.cpp limits_test.cpp detector_checks.cpp scenes.cpp test_images.cpp)
