// SPDX-License-Identifier: Apache-2.0
#include "camera/calibration_text.hpp"
#include "support/test_paths.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

using fidpose::CalibrationFormat;
using fidpose::CalibrationOptions;
using fidpose::CameraCalibration;
using fidpose::LensModel;
using fidpose::ParseError;
using fidpose::StatusCode;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tutorialText() {
  return slurp(fidpose::test::testDataDir().string() + "/real/tutorial_camera_params.yml");
}
std::string dataText(const char* name) {
  return slurp((fidpose::test::sourceDir() / "tests/unit/camera/data").string() + "/" + name);
}

/// A valid ROS file in which `from` is replaced by `to`.
std::string rosWith(const std::string& from, const std::string& to) {
  std::string text = dataText("ros_plumb_bob.yaml");
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

ParseError failure(const std::string& text, const CalibrationOptions& options = {}) {
  CameraCalibration cal;
  const ParseError e = fidpose::parseCameraCalibration(text, &cal, options);
  REQUIRE_FALSE(e.ok());
  return e;
}

}  // namespace

TEST_CASE("the OpenCV tutorial file reads, with the image size from the caller", "[camera][calibration]") {
  const std::string text = tutorialText();
  CameraCalibration cal;
  SECTION("without a size it is reported missing") {
    const ParseError e = fidpose::parseCameraCalibration(text, &cal);
    CHECK(e.code == StatusCode::kNotFound);
    CHECK(std::string(e.message).find("image_width, image_height: missing") == 0);
    CHECK(cal.camera.fx() == 0.0);  // unchanged
  }
  SECTION("with a size it gives the camera") {
    const ParseError e = fidpose::parseCameraCalibration(text, &cal, {640, 480});
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(cal.format == CalibrationFormat::kOpenCvFileStorage);
    CHECK(cal.camera.lens() == LensModel::kRadTan);
    CHECK(cal.camera.width() == 640);
    CHECK(cal.camera.height() == 480);
    CHECK(cal.camera.fx() == 628.158);
    CHECK(cal.camera.fy() == 628.156);
    CHECK(cal.camera.cx() == 324.099);
    CHECK(cal.camera.cy() == 260.908);
    REQUIRE(cal.camera.coefficientCount() == 5);
    CHECK(cal.camera.coefficients()[0] == 0.0995485);
    CHECK(cal.camera.coefficients()[3] == 0.00336531);
    CHECK(cal.camera.validate().ok());
  }
}

TEST_CASE("hand-written ROS and fisheye files read", "[camera][calibration]") {
  CameraCalibration cal;
  SECTION("ROS plumb_bob") {
    REQUIRE(fidpose::parseCameraCalibration(dataText("ros_plumb_bob.yaml"), &cal).ok());
    CHECK(cal.format == CalibrationFormat::kRosCameraInfo);
    CHECK(std::string(cal.camera_name) == "narrow_stereo/left");
    CHECK(cal.camera.width() == 1280);
    CHECK(cal.camera.height() == 720);
    CHECK(cal.camera.fx() == 912.4516);
    CHECK(cal.camera.cy() == 362.7171);
    CHECK(cal.camera.coefficientCount() == 5);
    CHECK(cal.camera.coefficients()[4] == -0.0227);
  }
  SECTION("ROS equidistant with block-sequence data") {
    const ParseError e = fidpose::parseCameraCalibration(dataText("ros_equidistant.yaml"), &cal);
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(cal.camera.lens() == LensModel::kFisheye);
    CHECK(std::string(cal.camera_name) == "t265_fisheye1");
    CHECK(cal.camera.fx() == 286.1809);
    CHECK(cal.camera.coefficients()[3] == 0.00837281);
  }
  SECTION("OpenCV sample output with fisheye_model: 1 and extrinsics") {
    const ParseError e = fidpose::parseCameraCalibration(dataText("opencv_fisheye.yml"), &cal);
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(cal.format == CalibrationFormat::kOpenCvFileStorage);
    CHECK(cal.camera.lens() == LensModel::kFisheye);
    CHECK(cal.camera.width() == 1920);
    CHECK(cal.camera.cx() == 9.6021911621093750e+02);
    CHECK(cal.camera.coefficients()[0] == -2.1336457133293152e-02);
  }
  SECTION("OpenCV rational model, 8 coefficients in a row") {
    REQUIRE(fidpose::parseCameraCalibration(dataText("opencv_rational.yml"), &cal).ok());
    CHECK(cal.camera.coefficientCount() == 8);
    CHECK(cal.camera.coefficients()[7] == 1.5521e-01);
  }
  SECTION("distortion_model: fisheye in an OpenCV-style file") {
    std::string text = tutorialText();
    text += "distortion_model: fisheye\n";
    const std::size_t at = text.find("rows: 5");
    text.replace(at, 7, "rows: 4");
    const std::size_t last = text.find(", 0 ]");
    text.replace(last, 5, " ]");
    const ParseError e = fidpose::parseCameraCalibration(text, &cal, {640, 480});
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(cal.camera.lens() == LensModel::kFisheye);
  }
  SECTION("a caller's size that agrees with the file is accepted") {
    CHECK(fidpose::parseCameraCalibration(dataText("ros_plumb_bob.yaml"), &cal, {1280, 720}).ok());
  }
}

TEST_CASE("malformed calibration files give errors naming line and field", "[camera][calibration]") {
  auto message = [](const ParseError& e) { return std::string(e.message); };
  SECTION("missing fields") {
    CHECK(message(failure(rosWith("camera_matrix:", "camera_matrixx:"))) ==
          "camera_matrix: required key missing");
    CHECK(message(failure(rosWith("distortion_coefficients:", "distortion:"))) ==
          "distortion_coefficients: required key missing");
    CHECK(message(failure(rosWith("image_height: 720\n", ""))) ==
          "image_height: missing (image_width is given)");
    CHECK(message(failure(rosWith("  cols: 3\n  data: [912", "  data: [912"))) ==
          "camera_matrix.cols: required key missing (line 5, column 1)");
    CHECK(failure(rosWith("camera_matrix:", "camera_matrixx:")).code == StatusCode::kNotFound);
  }
  SECTION("non-numeric data") {
    const ParseError e = failure(rosWith("641.0323", "six"));
    CHECK(message(e) == "camera_matrix.data[2]: must be a finite number, not 'six' (line 8, column 23)");
    CHECK(e.line == 8);
    CHECK(message(failure(rosWith("-0.3421", "\"-0.3421\"")))
              .find("distortion_coefficients.data[0]: must be a finite number") != std::string::npos);
    CHECK(message(failure(rosWith("image_width: 1280", "image_width: wide"))) ==
          "image_width: must be an integer in [1, 65536], not 'wide' (line 2, column 14)");
    CHECK(message(failure(rosWith("  rows: 1\n  cols: 5", "  rows: one\n  cols: 5"))) ==
          "distortion_coefficients.rows: must be an integer in [0, 1000], not 'one' (line 11, column 9)");
  }
  SECTION("wrong sizes") {
    CHECK(message(failure(rosWith("0, 0, 1]", "0, 0]"))) ==
          "camera_matrix.data: 8 numbers, but rows x cols = 3 x 3 = 9 (line 8, column 9)");
    CHECK(message(
              failure(rosWith("  rows: 3\n  cols: 3\n  data: [912", "  rows: 1\n  cols: 9\n  data: [912"))) ==
          "camera_matrix: 1 x 9, expected 3 x 3 (line 5, column 1)");
    CHECK(message(failure(rosWith("  rows: 1\n  cols: 5", "  rows: 1\n  cols: 4"))) ==
          "distortion_coefficients.data: 5 numbers, but rows x cols = 1 x 4 = 4 (line 13, column 9)");
    CHECK(message(failure(rosWith("-0.0227]", "-0.0227, 0.1, 0.2, 0.3]")
                              .replace(dataText("ros_plumb_bob.yaml").find("cols: 5"), 7, "cols: 8"))) ==
          "distortion_coefficients: 8 given; plumb_bob takes 5 coefficients (k1 k2 p1 p2 k3; 4 or none "
          "accepted) (line 10, column 1)");
    CHECK(message(
              failure(rosWith("  rows: 1\n  cols: 5\n  data: [-0.3421, 0.1289, 0.000812, -0.000319, -0.0227]",
                              "  rows: 2\n  cols: 2\n  data: [1, 2, 3, 4]"))) ==
          "distortion_coefficients: 2 x 2, expected a row or column vector (line 10, column 1)");
    CHECK(message(failure(rosWith("distortion_model: plumb_bob", "distortion_model: equidistant"))) ==
          "distortion_coefficients: 5 given; the fisheye model takes 4 coefficients (k1 k2 k3 k4) (line 10, "
          "column "
          "1)");
  }
  SECTION("bad values") {
    CHECK(message(failure(rosWith("912.4516", "-912.4516"))) ==
          "camera_matrix: fx (data[0]) = -912.452 must be positive (line 8, column 10)");
    CHECK(message(failure(rosWith("911.0845", "0"))) ==
          "camera_matrix: fy (data[4]) = 0 must be positive (line 8, column 36)");
    CHECK(message(failure(rosWith("641.0323", ".nan"))) ==
          "camera_matrix.data[2]: must be a finite number, not '.nan' (line 8, column 23)");
    CHECK(message(failure(rosWith("0.000812", ".NaN"))) ==
          "distortion_coefficients.data[2]: must be a finite number, not '.NaN' (line 13, column 27)");
    CHECK(message(failure(rosWith("-0.0227", "-.inf"))) ==
          "distortion_coefficients.data[4]: must be a finite number, not '-.inf' (line 13, column 48)");
    CHECK(message(failure(rosWith("image_width: 1280", "image_width: -1280"))) ==
          "image_width: must be an integer in [1, 65536], not '-1280' (line 2, column 14)");
    CHECK(message(failure(rosWith("912.4516, 0,", "912.4516, 2.5,"))).find("skew (data[1])") !=
          std::string::npos);
    CHECK(message(failure(rosWith("0, 0, 1]", "0, 0, 2]"))).find("expected [fx 0 cx; 0 fy cy; 0 0 1]") !=
          std::string::npos);
    CHECK(message(failure(rosWith("plumb_bob", "kannala_brandt")))
              .find("must be one of plumb_bob, rational_polynomial, equidistant, fisheye, not "
                    "'kannala_brandt'") != std::string::npos);
    CHECK(message(failure(
              rosWith("distortion_model: plumb_bob", "distortion_model: plumb_bob\nfisheye_model: 1"))) ==
          "fisheye_model: 1 contradicts distortion_model at line 9 (line 10, column 16)");
  }
  SECTION("truncated files") {
    const std::string full = dataText("ros_plumb_bob.yaml");
    const std::size_t cut = full.find("641.0323");
    CHECK(message(failure(full.substr(0, cut))) ==
          "did not find expected node content while parsing a flow node (line 9, column 1)");
    // Every prefix of the file fails cleanly or reads; none crashes.
    for (std::size_t n = 0; n < full.size(); n += 7) {
      CameraCalibration cal;
      const ParseError e = fidpose::parseCameraCalibration(full.substr(0, n), &cal);
      if (!e.ok()) CHECK(e.message[0] != '\0');
    }
    const std::string tutorial = tutorialText();
    CHECK(message(failure(tutorial.substr(0, tutorial.find("distortion_coefficients")), {640, 480})) ==
          "distortion_coefficients: required key missing");
  }
  SECTION("a size that disagrees with the caller's") {
    const ParseError e = failure(dataText("ros_plumb_bob.yaml"), {640, 480});
    CHECK(e.code == StatusCode::kInvalidArgument);
    CHECK(message(e) ==
          "image_width, image_height: 1280 x 720 in the file, but the images are 640 x 480 (line 2, column "
          "14)");
  }
  SECTION("matrix structure") {
    const ParseError scalar_then_keys =
        failure(rosWith("camera_matrix:\n  rows: 3", "camera_matrix: 3\n  rows: 3"));
    CHECK(message(scalar_then_keys).find("mapping values are not allowed") != std::string::npos);
    CHECK(scalar_then_keys.line == 6);
    CHECK(message(failure(rosWith("  rows: 3\n  cols: 3\n  data: [912",
                                  "  rows: 3\n  cols: 3\n  size: 9\n  data: [912"))) ==
          "camera_matrix.size: unknown key (known here: rows, cols, dt, data) (line 8, column 3)");
    CHECK(message(failure(rosWith("camera_matrix:\n", "camera_matrix: !!opencv-nd-matrix\n"))) ==
          "camera_matrix: unexpected tag '!!opencv-nd-matrix' (expected !!opencv-matrix) (line 5, column 1)");
    CHECK(message(failure(rosWith("  data: [912", "  dt: u\n  data: [912"))) ==
          "camera_matrix.dt: must be one of d, f, not 'u' (line 8, column 7)");
  }
}
