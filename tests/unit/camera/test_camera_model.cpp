// SPDX-License-Identifier: Apache-2.0
#include "camera/camera_model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "camera/fisheye_distortion.hpp"
#include "camera/pinhole_radtan.hpp"
#include "camera_test_util.hpp"

using fidpose::CameraModel;
using fidpose::LensModel;
using fidpose::test::fisheyeCamera;
using fidpose::test::radTanCamera;
using fidpose::test::randomPoint;

namespace {

/// d(u, v) / d(X, Y, Z) by central differences.
Eigen::Matrix<double, 2, 3> numericJacobian(const CameraModel& cam, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6 * std::max(1.0, p.norm());
    Eigen::Vector3d a = p, b = p;
    a[i] += h;
    b[i] -= h;
    Eigen::Vector2d pa, pb;
    REQUIRE(cam.project(a, &pa));
    REQUIRE(cam.project(b, &pb));
    J.col(i) = (pa - pb) / (2.0 * h);
  }
  return J;
}

}  // namespace

TEST_CASE("radial-tangential projection follows OpenCV's formula", "[camera]") {
  const double k[5] = {0.1, -0.05, 0.001, -0.002, 0.01};
  const CameraModel cam = CameraModel::radTan(640, 480, 800.0, 810.0, 320.0, 240.0, k);
  REQUIRE(cam.validate().ok());
  Eigen::Vector2d px;
  REQUIRE(cam.project({0.2, -0.1, 2.0}, &px));
  // x = 0.1, y = -0.05, r^2 = 0.0125.
  const double x = 0.1, y = -0.05, r2 = 0.0125;
  const double radial = 1 + 0.1 * r2 - 0.05 * r2 * r2 + 0.01 * r2 * r2 * r2;
  const double xd = x * radial + 2 * 0.001 * x * y + -0.002 * (r2 + 2 * x * x);
  const double yd = y * radial + 0.001 * (r2 + 2 * y * y) + 2 * -0.002 * x * y;
  CHECK(px.x() == Approx(800.0 * xd + 320.0).margin(1e-10));
  CHECK(px.y() == Approx(810.0 * yd + 240.0).margin(1e-10));
}

TEST_CASE("fisheye projection follows the Kannala–Brandt polynomial", "[camera]") {
  const CameraModel cam = fisheyeCamera();
  const double k[4] = {-0.013, 0.021, -0.0095, 0.0018};
  SECTION("an off-axis point") {
    const Eigen::Vector3d p(0.7, -0.4, 1.1);
    Eigen::Vector2d px;
    REQUIRE(cam.project(p, &px));
    const double r = std::hypot(p.x() / p.z(), p.y() / p.z());
    const double t = std::atan(r), t2 = t * t;
    const double td = t * (1 + k[0] * t2 + k[1] * t2 * t2 + k[2] * t2 * t2 * t2 + k[3] * t2 * t2 * t2 * t2);
    CHECK(px.x() == Approx(402.1 * td / r * p.x() / p.z() + 639.8).margin(1e-10));
    CHECK(px.y() == Approx(401.7 * td / r * p.y() / p.z() + 511.2).margin(1e-10));
  }
  SECTION("the optical axis and points next to it (no division by zero)") {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    REQUIRE(cam.project({0.0, 0.0, 2.0}, &px, &J));
    CHECK(px.x() == 639.8);
    CHECK(px.y() == 511.2);
    CHECK(J.allFinite());
    CHECK(J(0, 0) == Approx(402.1 / 2.0));
    REQUIRE(cam.project({1e-12, -1e-12, 1.0}, &px, &J));
    CHECK(px.x() == Approx(639.8 + 402.1e-12).margin(1e-15));
    CHECK(J(1, 1) == Approx(401.7));
  }
}

TEST_CASE("points not in front of the camera are rejected", "[camera]") {
  for (const CameraModel& cam : {radTanCamera(8), fisheyeCamera()}) {
    Eigen::Vector2d px(-7.0, -7.0);
    CHECK_FALSE(cam.project({0.1, 0.1, 0.0}, &px));
    CHECK_FALSE(cam.project({0.1, 0.1, -1.0}, &px));
    CHECK_FALSE(cam.project({std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0}, &px));
    CHECK(px.x() == -7.0);
  }
}

TEST_CASE("analytic Jacobians match central differences", "[camera]") {
  std::mt19937_64 gen(11);
  struct Case {
    CameraModel cam;
    double max_angle;
  };
  const Case cases[] = {{radTanCamera(4), 0.45},
                        {radTanCamera(5), 0.45},
                        {radTanCamera(8), 0.45},
                        {CameraModel::radTan(640, 480, 500, 500, 320, 240), 0.9},
                        {fisheyeCamera(), 1.4}};
  for (const Case& c : cases) {
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d p = randomPoint(gen, c.max_angle);
      Eigen::Vector2d px;
      Eigen::Matrix<double, 2, 3> J;
      REQUIRE(c.cam.project(p, &px, &J));
      const Eigen::Matrix<double, 2, 3> Jn = numericJacobian(c.cam, p);
      CHECK((J - Jn).norm() <= 1e-6 * (1.0 + Jn.norm()));
      Eigen::Vector2d px_only;
      REQUIRE(c.cam.project(p, &px_only));
      CHECK(px_only == px);
    }
  }
}

TEST_CASE("unproject inverts project", "[camera]") {
  std::mt19937_64 gen(23);
  SECTION("random points, every model") {
    struct Case {
      CameraModel cam;
      double max_angle;
    };
    const Case cases[] = {
        {radTanCamera(4), 0.5}, {radTanCamera(5), 0.5}, {radTanCamera(8), 0.5}, {fisheyeCamera(), 1.45}};
    for (const Case& c : cases) {
      for (int i = 0; i < 2000; ++i) {
        const Eigen::Vector3d p = randomPoint(gen, c.max_angle);
        Eigen::Vector2d px;
        REQUIRE(c.cam.project(p, &px));
        Eigen::Vector3d ray;
        REQUIRE(c.cam.unproject(px, &ray));
        CHECK(ray.norm() == Approx(1.0).margin(1e-12));
        CHECK((ray - p.normalized()).norm() < 1e-9);
        Eigen::Vector2d back;
        REQUIRE(c.cam.project(ray, &back));
        CHECK((back - px).norm() < 1e-9);
      }
    }
  }
  SECTION("every pixel of a grid over the image, project(unproject(px)) = px") {
    for (const CameraModel& cam : {radTanCamera(5), radTanCamera(8), fisheyeCamera()}) {
      for (int v = 0; v < cam.height(); v += 37) {
        for (int u = 0; u < cam.width(); u += 41) {
          const Eigen::Vector2d px(u, v);
          Eigen::Vector3d ray;
          if (cam.lens() == LensModel::kFisheye) {
            // This lens sees past 90 degrees in the image corners: those pixels have no ray in front.
            const double k[4] = {cam.coefficients()[0], cam.coefficients()[1], cam.coefficients()[2],
                                 cam.coefficients()[3]};
            const double r_d = std::hypot((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy());
            const double r_90 = fidpose::fisheyeThetaD(k, 0.5 * 3.14159265358979323846);
            if (std::abs(r_d - r_90) < 1e-6) continue;
            if (r_d > r_90) {
              CHECK_FALSE(cam.unproject(px, &ray));
              continue;
            }
          }
          REQUIRE(cam.unproject(px, &ray));
          Eigen::Vector2d back;
          REQUIRE(cam.project(ray, &back));
          CHECK((back - px).norm() < 1e-9);
        }
      }
    }
  }
}

TEST_CASE("unproject reports pixels the model cannot invert", "[camera]") {
  Eigen::Vector3d ray;
  SECTION("radial-tangential beyond the fold of strong barrel distortion") {
    const double k[4] = {-0.5, 0.0, 0.0, 0.0};  // r (1 - 0.5 r^2) peaks at r_d = 0.544
    const CameraModel cam = CameraModel::radTan(1000, 1000, 500, 500, 500, 500, k);
    CHECK(cam.unproject({500 + 500 * 0.5, 500}, &ray));
    CHECK_FALSE(cam.unproject({500 + 500 * 0.8, 500}, &ray));
    CHECK_FALSE(cam.unproject({500 + 500 * 0.8, 500 + 500 * 0.3}, &ray));
  }
  SECTION("fisheye beyond the polynomial's maximum, or behind the camera") {
    const double k_strong[4] = {-0.3, 0.0, 0.0, 0.0};  // theta (1 - 0.3 theta^2) peaks at 0.703
    const CameraModel strong = CameraModel::fisheye(1000, 1000, 300, 300, 500, 500, k_strong);
    CHECK(strong.unproject({500 + 300 * 0.6, 500}, &ray));
    CHECK_FALSE(strong.unproject({500 + 300 * 1.0, 500}, &ray));
    const double k_none[4] = {0, 0, 0, 0};
    const CameraModel plain = CameraModel::fisheye(1000, 1000, 300, 300, 500, 500, k_none);
    CHECK(plain.unproject({500 + 300 * 1.5, 500}, &ray));        // 86 degrees off axis
    CHECK_FALSE(plain.unproject({500 + 300 * 1.7, 500}, &ray));  // 97 degrees: behind
  }
  SECTION("non-finite pixels") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(radTanCamera(8).unproject({nan, 3.0}, &ray));
    CHECK_FALSE(fisheyeCamera().unproject({nan, 3.0}, &ray));
    CHECK_FALSE(CameraModel::radTan(10, 10, 5, 5, 5, 5).unproject({nan, 3.0}, &ray));
  }
}

TEST_CASE("validate names the bad field", "[camera]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double k5[5] = {0.1, 0.2, 0.0, 0.0, 0.0};
  auto detail = [](const CameraModel& cam) {
    const fidpose::Status s = cam.validate();
    REQUIRE_FALSE(s.ok());
    CHECK(s.code == fidpose::StatusCode::kInvalidArgument);
    return std::string(s.detail);
  };
  CHECK(radTanCamera(4).validate().ok());
  CHECK(radTanCamera(8).validate().ok());
  CHECK(fisheyeCamera().validate().ok());
  CHECK(CameraModel::radTan(640, 480, 500, 500, 320, 240).validate().ok());
  CHECK_FALSE(CameraModel().validate().ok());
  CHECK(detail(CameraModel::radTan(0, 480, 500, 500, 320, 240, k5)).find("image width") == 0);
  CHECK(detail(CameraModel::radTan(640, -1, 500, 500, 320, 240, k5)).find("image height") == 0);
  CHECK(detail(CameraModel::radTan(640, 480, -500, 500, 320, 240, k5)).find("fx") == 0);
  CHECK(detail(CameraModel::radTan(640, 480, 500, 0, 320, 240, k5)).find("fy") == 0);
  CHECK(detail(CameraModel::radTan(640, 480, 500, nan, 320, 240, k5)).find("fy") == 0);
  CHECK(detail(CameraModel::radTan(640, 480, 500, 500, nan, 240, k5)).find("cx") == 0);
  CHECK(detail(CameraModel::radTan(640, 480, 500, 500, 320, HUGE_VAL, k5)).find("cy") == 0);
  const double k3[3] = {0.1, 0.2, 0.3};
  CHECK(detail(CameraModel::radTan(640, 480, 500, 500, 320, 240, k3)).find("distortion coefficients") == 0);
  CHECK(detail(CameraModel::fisheye(640, 480, 500, 500, 320, 240, k5)).find("fisheye takes exactly 4") !=
        std::string::npos);
  const double k_bad[5] = {0.1, 0.2, 0.0, nan, 0.0};
  CHECK(detail(CameraModel::radTan(640, 480, 500, 500, 320, 240, k_bad)) ==
        "distortion coefficient p2 is not finite");
  const double k_fish_bad[4] = {0.1, 0.2, nan, 0.0};
  CHECK(detail(CameraModel::fisheye(640, 480, 500, 500, 320, 240, k_fish_bad)) ==
        "distortion coefficient k3 is not finite");
  CameraModel sized = CameraModel::radTan(0, 0, 500, 500, 320, 240, k5);
  sized.setImageSize(640, 480);
  CHECK(sized.validate().ok());
}

TEST_CASE("accessors and the renderer's PinholeRadtan convert both ways", "[camera]") {
  const CameraModel cam = radTanCamera(5);
  CHECK(cam.width() == 1280);
  CHECK(cam.height() == 960);
  CHECK(cam.fx() == 1010.5);
  CHECK(cam.fy() == 1008.25);
  CHECK(cam.cx() == 641.3);
  CHECK(cam.cy() == 478.9);
  CHECK(cam.lens() == LensModel::kRadTan);
  REQUIRE(cam.coefficients().size() == 5);
  CHECK(cam.coefficients()[4] == -0.012);
  CHECK(cam.hasDistortion());

  fidpose::PinholeRadtan pr;
  REQUIRE(fidpose::PinholeRadtan::fromCameraModel(cam, &pr));
  CHECK(pr.dist[4] == -0.012);
  CHECK(pr.dist[5] == 0.0);
  std::mt19937_64 gen(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = randomPoint(gen, 0.5);
    Eigen::Vector2d a;
    fidpose::Point2 b;
    REQUIRE(cam.project(p, &a));
    REQUIRE(pr.project(p, &b));
    CHECK(a.x() == b.x);
    CHECK(a.y() == b.y);
  }
  const CameraModel back = pr.toCameraModel();
  CHECK(back.coefficientCount() == 8);
  CHECK(back.validate().ok());
  CHECK_FALSE(fidpose::PinholeRadtan::fromCameraModel(fisheyeCamera(), &pr));
}
