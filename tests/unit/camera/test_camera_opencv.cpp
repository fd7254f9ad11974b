// SPDX-License-Identifier: Apache-2.0
// The core camera models against OpenCV's own projection, and OpenCV-written files through our reader.
#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "camera/calibration_text.hpp"
#include "camera/camera_model.hpp"
#include "camera_test_util.hpp"

using fidpose::CameraModel;
using fidpose::LensModel;

namespace {

cv::Mat cameraMatrix(const CameraModel& cam) {
  return (cv::Mat_<double>(3, 3) << cam.fx(), 0.0, cam.cx(), 0.0, cam.fy(), cam.cy(), 0.0, 0.0, 1.0);
}

cv::Mat distortion(const CameraModel& cam) {
  cv::Mat d(static_cast<int>(cam.coefficients().size()), 1, CV_64F);
  for (int i = 0; i < d.rows; ++i) d.at<double>(i) = cam.coefficients()[static_cast<std::size_t>(i)];
  return d;
}

std::vector<cv::Point3d> randomPoints(std::uint64_t seed, double max_angle, int n) {
  std::mt19937_64 gen(seed);
  std::vector<cv::Point3d> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = fidpose::test::randomPoint(gen, max_angle);
    out.emplace_back(p.x(), p.y(), p.z());
  }
  return out;
}

}  // namespace

TEST_CASE("radial-tangential projection matches cv::projectPoints to 1e-9 px", "[camera][opencv]") {
  for (int n : {4, 5, 8}) {
    INFO(n << " coefficients");
    const CameraModel cam = fidpose::test::radTanCamera(n);
    const std::vector<cv::Point3d> points = randomPoints(100 + static_cast<std::uint64_t>(n), 0.6, 5000);
    std::vector<cv::Point2d> expected;
    const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
    cv::projectPoints(points, zero, zero, cameraMatrix(cam), distortion(cam), expected);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d px;
      REQUIRE(cam.project({points[i].x, points[i].y, points[i].z}, &px));
      worst = std::max(worst, std::hypot(px.x() - expected[i].x, px.y() - expected[i].y));
    }
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("the radial-tangential Jacobian matches OpenCV's d(pixel)/d(translation)", "[camera][opencv]") {
  // With no rotation and the point at the origin, OpenCV's derivative w.r.t. the translation is
  // d(pixel)/d(p_C).
  const CameraModel cam = fidpose::test::radTanCamera(8);
  const std::vector<cv::Point3d> points = randomPoints(7, 0.6, 200);
  for (const cv::Point3d& p : points) {
    const std::vector<cv::Point3d> origin{cv::Point3d(0, 0, 0)};
    std::vector<cv::Point2d> px_cv;
    cv::Mat jacobian;
    const cv::Mat tvec = (cv::Mat_<double>(3, 1) << p.x, p.y, p.z);
    cv::projectPoints(origin, cv::Mat::zeros(3, 1, CV_64F), tvec, cameraMatrix(cam), distortion(cam), px_cv,
                      jacobian);
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    REQUIRE(cam.project({p.x, p.y, p.z}, &px, &J));
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) {
        CHECK(J(r, c) == Approx(jacobian.at<double>(r, 3 + c)).epsilon(1e-9).margin(1e-9));
      }
    }
  }
}

TEST_CASE("fisheye projection matches cv::fisheye::projectPoints to 1e-9 px", "[camera][opencv]") {
  const CameraModel cam = fidpose::test::fisheyeCamera();
  const std::vector<cv::Point3d> points = randomPoints(31, 1.45, 5000);
  std::vector<cv::Point2d> expected;
  cv::Mat jacobian;
  cv::fisheye::projectPoints(points, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(cam),
                             distortion(cam), 0.0, jacobian);
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d px;
    REQUIRE(cam.project({points[i].x, points[i].y, points[i].z}, &px));
    worst = std::max(worst, std::hypot(px.x() - expected[i].x, px.y() - expected[i].y));
  }
  CHECK(worst < 1e-9);
  // Jacobian: columns 11..13 of OpenCV's 2N x 15 matrix are d(pixel)/d(translation) = d(pixel)/d(p_C) here.
  for (std::size_t i = 0; i < points.size(); i += 25) {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    REQUIRE(cam.project({points[i].x, points[i].y, points[i].z}, &px, &J));
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) {
        CHECK(J(r, c) ==
              Approx(jacobian.at<double>(2 * static_cast<int>(i) + r, 11 + c)).epsilon(1e-7).margin(1e-7));
      }
    }
  }
}

TEST_CASE("files written by cv::FileStorage read back exactly", "[camera][opencv][calibration]") {
  auto write = [](const CameraModel& cam, const char* model) {
    cv::FileStorage fs("calibration.yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "calibration_time"
       << "today";
    fs << "image_width" << cam.width();
    fs << "image_height" << cam.height();
    if (model != nullptr) fs << "distortion_model" << model;
    fs << "camera_matrix" << cameraMatrix(cam);
    fs << "distortion_coefficients" << distortion(cam);
    fs << "avg_reprojection_error" << 0.25;
    fs << "per_view_reprojection_errors" << cv::Mat((cv::Mat_<float>(3, 1) << 0.2f, 0.3f, 0.25f));
    fs << "image_points" << cv::Mat(2, 3, CV_32FC2, cv::Scalar(1.5, 2.5));
    return fs.releaseAndGetString();
  };
  struct Case {
    CameraModel cam;
    const char* model;
  };
  const Case cases[] = {{fidpose::test::radTanCamera(4), nullptr},
                        {fidpose::test::radTanCamera(5), nullptr},
                        {fidpose::test::radTanCamera(8), "rational_polynomial"},
                        {fidpose::test::fisheyeCamera(), "fisheye"}};
  for (const Case& c : cases) {
    const std::string text = write(c.cam, c.model);
    INFO(text);
    fidpose::CameraCalibration cal;
    const fidpose::ParseError e = fidpose::parseCameraCalibration(text, &cal);
    INFO(e.message);
    REQUIRE(e.ok());
    CHECK(cal.format == fidpose::CalibrationFormat::kOpenCvFileStorage);
    CHECK(cal.camera.lens() == c.cam.lens());
    CHECK(cal.camera.width() == c.cam.width());
    CHECK(cal.camera.fx() == c.cam.fx());
    CHECK(cal.camera.cy() == c.cam.cy());
    REQUIRE(cal.camera.coefficientCount() == c.cam.coefficientCount());
    for (int i = 0; i < c.cam.coefficientCount(); ++i) {
      CHECK(cal.camera.coefficients()[static_cast<std::size_t>(i)] ==
            c.cam.coefficients()[static_cast<std::size_t>(i)]);
    }
  }
}
