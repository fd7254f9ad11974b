// SPDX-License-Identifier: Apache-2.0
#include "geometry/so3.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "geometry/pose.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

Vector3d randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

bool isRotation(const Matrix3d& R, double tol) {
  return (R * R.transpose() - Matrix3d::Identity()).norm() < tol && std::abs(R.determinant() - 1.0) < tol;
}

// The rotation vector of R_a R_b^T without logSO3 (through Eigen's AngleAxis), to test logSO3 against.
double angleBetween(const Matrix3d& R_a, const Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a * R_b.transpose()).angle();
}

}  // namespace

TEST_CASE("skew is the cross product matrix", "[geometry]") {
  const Vector3d v(0.3, -1.2, 2.5), u(-0.7, 0.4, 1.1);
  CHECK((fidpose::skew(v) * u - v.cross(u)).norm() < 1e-15);
  CHECK((fidpose::skew(v) + fidpose::skew(v).transpose()).norm() == 0.0);
}

TEST_CASE("expSO3 matches the axis-angle rotation", "[geometry]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d axis = randomUnit(rng);
    const double a = angle(rng);
    const Matrix3d R = fidpose::expSO3(a * axis);
    CHECK((R - Eigen::AngleAxisd(a, axis).toRotationMatrix()).norm() < 1e-14);
    CHECK(isRotation(R, 1e-14));
  }
  CHECK(fidpose::expSO3(Vector3d::Zero()) == Matrix3d::Identity());
}

TEST_CASE("logSO3 inverts expSO3 near 0, in general and near pi", "[geometry]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  SECTION("random angles in [0, pi)") {
    for (int i = 0; i < 10000; ++i) {
      const Vector3d w = (kPi * u01(rng)) * randomUnit(rng);
      const Vector3d back = fidpose::logSO3(fidpose::expSO3(w));
      REQUIRE((back - w).norm() < 1e-12);
    }
  }
  SECTION("tiny angles keep relative precision") {
    for (int i = 0; i < 2000; ++i) {
      const double a = std::pow(10.0, -12.0 + 10.0 * u01(rng));  // 1e-12 .. 1e-2 rad
      const Vector3d w = a * randomUnit(rng);
      const Vector3d back = fidpose::logSO3(fidpose::expSO3(w));
      REQUIRE((back - w).norm() <= 1e-9 * a + 1e-18);
    }
    CHECK(fidpose::logSO3(Matrix3d::Identity()).norm() == 0.0);
  }
  SECTION("angles within 1e-12 .. 1e-2 of pi") {
    for (int i = 0; i < 2000; ++i) {
      const double eps = std::pow(10.0, -12.0 + 10.0 * u01(rng));
      const Vector3d axis = randomUnit(rng);
      const Vector3d w = (kPi - eps) * axis;
      const Matrix3d R = fidpose::expSO3(w);
      const Vector3d back = fidpose::logSO3(R);
      // Near pi the axis sign is ill-determined only at pi itself: compare rotations and the angle.
      REQUIRE(std::abs(back.norm() - (kPi - eps)) < 1e-9);
      REQUIRE(angleBetween(fidpose::expSO3(back), R) < 1e-9);
      REQUIRE(back.norm() <= kPi + 1e-15);
    }
  }
  SECTION("exactly pi about each axis") {
    for (int k = 0; k < 3; ++k) {
      const Vector3d w = kPi * Vector3d::Unit(k);
      const Vector3d back = fidpose::logSO3(fidpose::expSO3(w));
      CHECK(std::abs(back.norm() - kPi) < 1e-12);
      CHECK(std::abs(std::abs(back[k]) - kPi) < 1e-12);
    }
  }
}

TEST_CASE("SO(3) Jacobians agree with numeric differences", "[geometry]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    // Include small vectors, where the Taylor branches are used.
    const double a = (i % 4 == 0) ? 1e-5 * u01(rng) : 3.0 * u01(rng);
    const Vector3d phi = a * randomUnit(rng);
    const Matrix3d R = fidpose::expSO3(phi);
    Matrix3d Jl_num, Jr_num;
    for (int k = 0; k < 3; ++k) {
      const Vector3d d = h * Vector3d::Unit(k);
      // exp(phi + d) = exp(Jl d) exp(phi) = exp(phi) exp(Jr d), central differences.
      const Vector3d l = fidpose::logSO3(fidpose::expSO3(phi + d) * R.transpose()) -
                         fidpose::logSO3(fidpose::expSO3(phi - d) * R.transpose());
      const Vector3d r = fidpose::logSO3(R.transpose() * fidpose::expSO3(phi + d)) -
                         fidpose::logSO3(R.transpose() * fidpose::expSO3(phi - d));
      Jl_num.col(k) = l / (2.0 * h);
      Jr_num.col(k) = r / (2.0 * h);
    }
    const Matrix3d Jl = fidpose::leftJacobianSO3(phi), Jr = fidpose::rightJacobianSO3(phi);
    REQUIRE((Jl - Jl_num).norm() < 1e-8);
    REQUIRE((Jr - Jr_num).norm() < 1e-8);
    REQUIRE((fidpose::leftJacobianInverseSO3(phi) * Jl - Matrix3d::Identity()).norm() < 1e-12);
    REQUIRE((fidpose::rightJacobianInverseSO3(phi) * Jr - Matrix3d::Identity()).norm() < 1e-12);
  }
}

TEST_CASE("rotationAngleBetween and the Pose convention", "[geometry]") {
  const Matrix3d R_a = fidpose::expSO3({0.1, 0.2, -0.3});
  const Matrix3d R_b = R_a * fidpose::expSO3({0.0, 0.0, 0.25});
  CHECK(fidpose::rotationAngleBetween(R_b, R_a) == Approx(0.25).margin(1e-14));
  const fidpose::Pose T_C_T = fidpose::makePose(R_a, {0.5, -0.2, 2.0});
  const Vector3d p_T(0.05, 0.05, 0.0);
  const Vector3d p_C = T_C_T * p_T;
  CHECK((p_C - (R_a * p_T + Vector3d(0.5, -0.2, 2.0))).norm() < 1e-15);
  CHECK((fidpose::inversePose(T_C_T) * p_C - p_T).norm() < 1e-15);
}
