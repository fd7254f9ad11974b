# SPDX-License-Identifier: Apache-2.0
# The V4L2 capture source against a fake of the kernel interface (fake_v4l2_device.*), and against a real
# /dev/video* device when there is one.
fidpose_add_test(NAME test_platform_capture_v4l2 HOST
  SOURCES fake_v4l2_device.cpp fake_v4l2_frames.cpp test_v4l2_formats.cpp test_v4l2_negotiation.cpp
    test_v4l2_streaming.cpp test_v4l2_faults.cpp test_v4l2_controls.cpp test_v4l2_real_device.cpp
  LIBS fidpose::platform_v4l2)
fidpose_add_test(NAME test_platform_capture_v4l2_alloc HOST
  SOURCES fake_v4l2_device.cpp fake_v4l2_frames.cpp test_v4l2_alloc.cpp
  LIBS fidpose::platform_v4l2 fidpose_alloc_counter)
