// SPDX-License-Identifier: Apache-2.0
// Defect: a distortion that cannot be inverted over the image (k1 = -50, or 1e300) was accepted, and every
// corner then fell back to pixel level. The check refuses it where the calibration is read.
#include "camera/distortion_check.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "camera/calibration_text.hpp"
#include "support/test_paths.hpp"

using fidpose::CameraCalibration;
using fidpose::CameraModel;
using fidpose::checkDistortionInvertible;
using fidpose::ParseError;

namespace {

std::string dataText(const char* name) {
  std::ifstream in((fidpose::test::sourceDir() / "tests/unit/camera/data" / name).string(), std::ios::binary);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The ROS plumb_bob file (1280x720, fx 912) with its coefficients replaced by `data`.
std::string plumbBobWith(const std::string& data) {
  std::string text = dataText("ros_plumb_bob.yaml");
  const std::string from = "data: [-0.3421, 0.1289, 0.000812, -0.000319, -0.0227]";
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), "data: [" + data + "]");
}

std::string parseMessage(const std::string& text) {
  CameraCalibration cal;
  const ParseError e = fidpose::parseCameraCalibration(text, &cal);
  REQUIRE_FALSE(e.ok());
  CHECK(cal.camera.fx() == 0.0);  // unchanged
  return e.message;
}

}  // namespace

TEST_CASE("distortion not invertible over the image: a folding k1 is refused naming the fold and the corner",
          "[camera][calibration][distortion]") {
  SECTION("the model alone") {
    const double k[5] = {-50.0, 0.0, 0.0, 0.0, 0.0};
    const CameraModel cam = CameraModel::radTan(1280, 720, 912.0, 911.0, 641.0, 362.7, k);
    REQUIRE(cam.validate().ok());
    const fidpose::DistortionInvertibility inv = checkDistortionInvertible(cam);
    CHECK_FALSE(inv.ok);
    INFO(inv.text);
    // d(r (1 - 50 r^2))/dr = 1 - 150 r^2 vanishes at r = 0.0816; the corner's radius is about 0.8.
    CHECK(std::string(inv.text).find("the radial map folds at r = 0.08") != std::string::npos);
    CHECK(std::string(inv.text).find("inside the image's corner radius 0.8") != std::string::npos);
    CHECK(std::string(inv.text).find("k1 = -50") != std::string::npos);
  }
  SECTION("read from a file: the error names the field and its line") {
    const std::string message = parseMessage(plumbBobWith("-50, 0, 0, 0, 0"));
    INFO(message);
    CHECK(message.find(
              "distortion_coefficients: not invertible over the image (the radial map folds at r = ") == 0);
    CHECK(message.find("k1 = -50)") != std::string::npos);
    CHECK(message.find("(line 10, column 1)") != std::string::npos);
  }
  SECTION("a rational model with a pole inside the image") {
    const double k[8] = {0.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.0, 0.0};  // den = 1 - 2 r^2: a pole at r = 0.707
    const CameraModel cam = CameraModel::radTan(1280, 720, 600.0, 600.0, 640.0, 360.0, k);
    const fidpose::DistortionInvertibility inv = checkDistortionInvertible(cam);
    CHECK_FALSE(inv.ok);
    INFO(inv.text);
    CHECK(std::string(inv.text).find("k4 = -2") != std::string::npos);
  }
  SECTION("a tangential term that folds the border: undistortion does not converge there") {
    const double k[5] = {0.0, 0.0, 0.0, 3.0, 0.0};
    const CameraModel cam = CameraModel::radTan(1280, 720, 600.0, 600.0, 640.0, 360.0, k);
    const fidpose::DistortionInvertibility inv = checkDistortionInvertible(cam);
    CHECK_FALSE(inv.ok);
    INFO(inv.text);
    CHECK(std::string(inv.text).find("undistortion does not converge at pixel") != std::string::npos);
    CHECK(std::string(inv.text).find("p2 = 3") != std::string::npos);
  }
  SECTION("a fisheye whose theta_d folds before the corner") {
    const double k[4] = {-0.6, 0.0, 0.0, 0.0};  // theta (1 - 0.6 theta^2): folds at theta = 0.745
    const CameraModel cam = CameraModel::fisheye(1280, 960, 400.0, 400.0, 640.0, 480.0, k);
    const fidpose::DistortionInvertibility inv = checkDistortionInvertible(cam);
    CHECK_FALSE(inv.ok);
    INFO(inv.text);
    CHECK(std::string(inv.text).find("folds at r = 0.74") != std::string::npos);
  }
}

TEST_CASE("distortion not invertible over the image: absurd coefficients are refused with their key path",
          "[camera][calibration][distortion]") {
  std::string message = parseMessage(plumbBobWith("1e300, 0, 0, 0, 0"));
  INFO(message);
  CHECK(message.find(
            "distortion_coefficients.data[0]: k1 = 1e+300 is not a plausible distortion coefficient") == 0);
  CHECK(message.find("(line 13, column 10)") != std::string::npos);
  message = parseMessage(plumbBobWith("0, 0, 0, -2e7, 0"));
  CHECK(message.find("distortion_coefficients.data[3]: p2 = -2e+07") == 0);
  // Non-finite values are refused by the number rule, with the key path too.
  message = parseMessage(plumbBobWith(".nan, 0, 0, 0, 0"));
  CHECK(message.find("distortion_coefficients.data[0]: must be a finite number") == 0);
  // And a focal length no lens has.
  std::string text = dataText("ros_plumb_bob.yaml");
  text.replace(text.find("912.4516"), 8, "1e300");
  message = parseMessage(text);
  CHECK(message.find("camera_matrix.data[0]: fx = 1e+300 is not a plausible focal length") == 0);
}

TEST_CASE("distortion not invertible over the image: real calibrations pass",
          "[camera][calibration][distortion]") {
  // Every calibration shipped with the tests: pincushion, barrel, rational (its radius near an asymptote),
  // and two fisheyes whose image corners lie beyond 90 degrees.
  for (const char* name :
       {"ros_plumb_bob.yaml", "ros_equidistant.yaml", "opencv_fisheye.yml", "opencv_rational.yml"}) {
    INFO(name);
    CameraCalibration cal;
    const ParseError e = fidpose::parseCameraCalibration(dataText(name), &cal);
    INFO(e.message);
    CHECK(e.ok());
    CHECK(checkDistortionInvertible(cal.camera).ok);
  }
  const double none[5] = {0, 0, 0, 0, 0};
  CHECK(checkDistortionInvertible(CameraModel::radTan(640, 480, 500, 500, 320, 240, none)).ok);
  // Mild barrel distortion whose fold lies outside the image's corner.
  const double barrel[5] = {-0.2, 0.0, 0.0, 0.0, 0.0};  // folds at r = 1.29, distorted radius 0.86
  CHECK(checkDistortionInvertible(CameraModel::radTan(640, 480, 500, 500, 320, 240, barrel)).ok);
  // The same lens on a wider sensor: the corner's radius (1.26) is beyond the fold's distorted radius.
  const CameraModel wide = CameraModel::radTan(2560, 1920, 1016, 1016, 1280, 960, barrel);
  const fidpose::DistortionInvertibility inv = checkDistortionInvertible(wide);
  CHECK_FALSE(inv.ok);
  CHECK(std::string(inv.text).find("folds at r = 1.29") != std::string::npos);
}
