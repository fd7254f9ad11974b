# SPDX-License-Identifier: Apache-2.0
fidpose_add_test(NAME test_metrology
  SOURCES test_pose_errors.cpp test_error_stats.cpp test_iso9283.cpp test_influencing_params.cpp
          test_correlation.cpp test_consistency.cpp
  LIBS fidpose::metrology)
