// SPDX-License-Identifier: Apache-2.0
#include "platform/files/camera_calibration_file.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "scratch_dir.hpp"
#include "support/test_paths.hpp"

using fidpose::CameraCalibration;
using fidpose::LensModel;
using fidpose::platform::loadCameraCalibration;

TEST_CASE("loadCameraCalibration reads OpenCV and ROS files", "[platform][files][calibration]") {
  CameraCalibration cal;
  std::string error;
  SECTION("the OpenCV tutorial file with the image size given") {
    const std::string path = fidpose::test::testDataDir().string() + "/real/tutorial_camera_params.yml";
    CHECK_FALSE(loadCameraCalibration(path, &cal, &error));
    CHECK(error ==
          "'" + path +
              "': image_width, image_height: missing (the file has no image size and none was given)");
    REQUIRE(loadCameraCalibration(path, &cal, &error, {640, 480}));
    CHECK(cal.camera.fx() == 628.158);
    CHECK(cal.camera.coefficientCount() == 5);
  }
  SECTION("the hand-written files") {
    const std::string data = (fidpose::test::sourceDir() / "tests/unit/camera/data").string();
    REQUIRE(loadCameraCalibration(data + "/ros_plumb_bob.yaml", &cal, &error));
    CHECK(cal.camera.width() == 1280);
    REQUIRE(loadCameraCalibration(data + "/ros_equidistant.yaml", &cal, &error));
    CHECK(cal.camera.lens() == LensModel::kFisheye);
    REQUIRE(loadCameraCalibration(data + "/opencv_fisheye.yml", &cal, &error));
    CHECK(cal.camera.lens() == LensModel::kFisheye);
    REQUIRE(loadCameraCalibration(data + "/opencv_rational.yml", &cal, &error));
    CHECK(cal.camera.coefficientCount() == 8);
  }
}

TEST_CASE("loadCameraCalibration errors name the file, the line and the field",
          "[platform][files][calibration]") {
  const fidpose::test::ScratchDir dir;
  CameraCalibration cal;
  std::string error;
  SECTION("a missing file") {
    CHECK_FALSE(loadCameraCalibration(dir.file("cam.yml"), &cal, &error));
    CHECK(error.find("cannot open '" + dir.file("cam.yml") + "'") == 0);
  }
  SECTION("a malformed file") {
    std::ofstream(dir.file("cam.yml")) << "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n"
                                          "  cols: 3\n  data: [1, 0, 1, 0, 1, 1, 0, 0]\n";
    CHECK_FALSE(loadCameraCalibration(dir.file("cam.yml"), &cal, &error));
    std::string expected = "'";
    expected += dir.file("cam.yml");
    expected += "': camera_matrix.data: 8 numbers, but rows x cols = 3 x 3 = 9 (line 6, column 9)";
    CHECK(error == expected);
    CHECK(cal.camera.fx() == 0.0);
  }
  SECTION("a binary file") {
    std::ofstream(dir.file("cam.yml"), std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0", 10);
    CHECK_FALSE(loadCameraCalibration(dir.file("cam.yml"), &cal, &error));
    INFO(error);
    CHECK(error.find("(line 1, column 1)") != std::string::npos);
  }
}
