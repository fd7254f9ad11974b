# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_core SOURCES fixed_vector_test.cpp status_test.cpp test_random.cpp LIBS fidpose::base)
