// SPDX-License-Identifier: Apache-2.0
#include "geometry/rotation_conversions.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "geometry/so3.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE("quaternions (w, x, y, z) round trip and agree with Eigen's", "[geometry]") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    Vector4d q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    if (q[0] < 0) q = -q;
    if (i % 10 == 0) q[0] = 1e-9 * std::abs(n(rng)), q.normalize();  // angles near pi
    const Matrix3d R = fidpose::rotationFromQuaternionWxyz(q);
    const Eigen::Quaterniond qe(q[0], q[1], q[2], q[3]);
    REQUIRE((R - qe.toRotationMatrix()).norm() < 1e-14);
    const Vector4d back = fidpose::quaternionWxyzFromRotation(R);
    REQUIRE(back[0] >= 0.0);
    // Unique up to sign (the sign is ambiguous only at w = 0).
    REQUIRE(std::min((back - q).norm(), (back + q).norm()) < 1e-12);
  }
  SECTION("an unnormalised quaternion is normalised; a zero one gives NaN") {
    const Matrix3d R = fidpose::rotationFromQuaternionWxyz({2.0, 0.0, 0.0, 2.0});
    CHECK((R - fidpose::expSO3({0.0, 0.0, kPi / 2})).norm() < 1e-15);
    CHECK_FALSE(fidpose::rotationFromQuaternionWxyz(Vector4d::Zero()).allFinite());
  }
}

TEST_CASE("ZYX Euler angles", "[geometry]") {
  SECTION("R = Rz(yaw) Ry(pitch) Rx(roll)") {
    const fidpose::EulerZyx e{0.3, -0.4, 1.2};
    const Matrix3d R = fidpose::rotationFromEulerZyx(e);
    const Matrix3d expected =
        (Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Vector3d::UnitY()) *
         Eigen::AngleAxisd(1.2, Vector3d::UnitX()))
            .toRotationMatrix();
    CHECK((R - expected).norm() < 1e-15);
  }
  SECTION("round trip away from gimbal lock") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> yaw(-kPi + 1e-9, kPi), pitch(-kPi / 2 + 1e-6, kPi / 2 - 1e-6);
    for (int i = 0; i < 10000; ++i) {
      const fidpose::EulerZyx e{yaw(rng), pitch(rng), yaw(rng)};
      const fidpose::EulerZyx b = fidpose::eulerZyxFromRotation(fidpose::rotationFromEulerZyx(e));
      REQUIRE(b.yaw_z == Approx(e.yaw_z).margin(1e-9));
      REQUIRE(b.pitch_y == Approx(e.pitch_y).margin(1e-9));
      REQUIRE(b.roll_x == Approx(e.roll_x).margin(1e-9));
    }
  }
  SECTION("at gimbal lock the rotation is kept with roll = 0") {
    for (double p : {kPi / 2, -kPi / 2}) {
      const Matrix3d R = fidpose::rotationFromEulerZyx({0.7, p, 0.2});
      const fidpose::EulerZyx b = fidpose::eulerZyxFromRotation(R);
      CHECK(b.roll_x == 0.0);
      CHECK(b.pitch_y == Approx(p).margin(1e-12));
      CHECK((fidpose::rotationFromEulerZyx(b) - R).norm() < 1e-12);
    }
  }
}
