# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_geometry SOURCES test_so3.cpp test_rotation_conversions.cpp LIBS fidpose::geometry)
