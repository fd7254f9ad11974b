# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_p3p SOURCES test_p3p.cpp LIBS fidpose::pose)
fidpose_add_test(NAME test_ransac SOURCES test_ransac.cpp LIBS fidpose::pose fidpose_alloc_counter)
