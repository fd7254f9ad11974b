# SPDX-License-Identifier: Apache-2.0
# Camera models and the calibration text reader (core only: also run in the aarch64 cross build).
fidpose_add_test(NAME test_camera
  SOURCES test_pinhole_radtan.cpp test_camera_model.cpp test_calibration_text.cpp test_distortion_check.cpp
  LIBS fidpose::camera)

# The models against OpenCV's cv::projectPoints and cv::fisheye::projectPoints; FileStorage files read back.
fidpose_add_test(NAME test_camera_opencv HOST SOURCES test_camera_opencv.cpp
  LIBS fidpose::camera ${OpenCV_LIBS} opencv_calib3d)
