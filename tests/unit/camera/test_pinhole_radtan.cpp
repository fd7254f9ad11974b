// SPDX-License-Identifier: Apache-2.0
#include "camera/pinhole_radtan.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using fidpose::PinholeRadtan;
using fidpose::Point2;

namespace {

PinholeRadtan testCamera() {
  PinholeRadtan cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = 800.0;
  cam.fy = 810.0;
  cam.cx = 320.0;
  cam.cy = 240.0;
  const double d[8] = {0.1, -0.05, 0.001, -0.002, 0.01, 0.02, 0.003, 0.0004};
  for (int i = 0; i < 8; ++i) cam.dist[i] = d[i];
  return cam;
}

}  // namespace

TEST_CASE("project follows OpenCV's rational radial-tangential formula", "[camera]") {
  PinholeRadtan cam = testCamera();
  Point2 px;
  SECTION("without distortion it is the pinhole projection") {
    for (double& c : cam.dist) c = 0.0;
    REQUIRE(cam.project({0.2, -0.1, 2.0}, &px));
    CHECK(px.x == Approx(400.0).margin(1e-12));
    CHECK(px.y == Approx(199.5).margin(1e-12));
    CHECK_FALSE(cam.hasDistortion());
  }
  SECTION("with all eight coefficients it matches the hand-evaluated formula") {
    // x = 0.1, y = -0.05, r^2 = 0.0125; values from the formula in the header evaluated separately.
    REQUIRE(cam.project({0.2, -0.1, 2.0}, &px));
    CHECK(px.x == Approx(400.0193191329739).margin(1e-9));
    CHECK(px.y == Approx(199.49021968893194).margin(1e-9));
  }
  SECTION("each coefficient enters as in OpenCV") {
    for (double& c : cam.dist) c = 0.0;
    cam.dist[0] = -0.2;  // k1 only: u = fx * x * (1 + k1 r^2) + cx
    REQUIRE(cam.project({0.3, 0.4, 1.0}, &px));
    const double r2 = 0.25;
    CHECK(px.x == Approx(800.0 * 0.3 * (1 - 0.2 * r2) + 320.0).margin(1e-12));
    CHECK(px.y == Approx(810.0 * 0.4 * (1 - 0.2 * r2) + 240.0).margin(1e-12));
    cam.dist[0] = 0.0;
    cam.dist[2] = 0.01;  // p1: x += 2 p1 x y, y += p1 (r^2 + 2 y^2)
    REQUIRE(cam.project({0.3, 0.4, 1.0}, &px));
    CHECK(px.x == Approx(800.0 * (0.3 + 2 * 0.01 * 0.3 * 0.4) + 320.0).margin(1e-12));
    CHECK(px.y == Approx(810.0 * (0.4 + 0.01 * (r2 + 2 * 0.16)) + 240.0).margin(1e-12));
  }
  SECTION("points behind or on the camera plane are rejected") {
    px = {-7, -7};
    CHECK_FALSE(cam.project({0.1, 0.1, 0.0}, &px));
    CHECK_FALSE(cam.project({0.1, 0.1, -1.0}, &px));
    CHECK(px.x == -7.0);
  }
}

TEST_CASE("unproject inverts project to 1e-9", "[camera]") {
  const PinholeRadtan cam = testCamera();
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> ux(-0.45, 0.45), uz(0.2, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double z = uz(gen);
    const Eigen::Vector3d p(ux(gen) * z, ux(gen) * z, z);
    Point2 px;
    REQUIRE(cam.project(p, &px));
    Eigen::Vector3d ray;
    REQUIRE(cam.unproject(px, &ray));
    CHECK(ray.norm() == Approx(1.0).margin(1e-12));
    CHECK((ray - p.normalized()).norm() < 1e-9);
    Point2 back;
    REQUIRE(cam.project(ray, &back));
    CHECK(std::abs(back.x - px.x) < 1e-9);
    CHECK(std::abs(back.y - px.y) < 1e-9);
  }
}

TEST_CASE("ideal camera centres the principal point", "[camera]") {
  const PinholeRadtan cam = PinholeRadtan::ideal(1280, 960, 1000.0);
  CHECK(cam.cx == 639.5);
  CHECK(cam.cy == 479.5);
  Eigen::Vector3d ray;
  REQUIRE(cam.unproject({639.5, 479.5}, &ray));
  CHECK((ray - Eigen::Vector3d::UnitZ()).norm() < 1e-15);
}
