// SPDX-License-Identifier: Apache-2.0
#include "metrology/pose_errors.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "geometry/rotation_conversions.hpp"
#include "geometry/so3.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;
using fidpose::Matrix6d;
using fidpose::Vector6d;

namespace {
constexpr double kPi = 3.14159265358979323846;

Matrix3d rotationZyx(double roll_x, double pitch_y, double yaw_z) {
  fidpose::EulerZyx e;
  e.roll_x = roll_x;
  e.pitch_y = pitch_y;
  e.yaw_z = yaw_z;
  return fidpose::rotationFromEulerZyx(e);
}

Matrix6d diagonalCovariance(const Vector6d& sigmas) { return sigmas.cwiseProduct(sigmas).asDiagonal(); }
}  // namespace

TEST_CASE("angles wrap to the half-open interval from -pi to pi", "[metrology]") {
  CHECK(fidpose::wrapAngle(kPi) == Approx(kPi).margin(1e-15));
  CHECK(fidpose::wrapAngle(-kPi) == Approx(kPi).margin(1e-15));
  CHECK(fidpose::wrapAngle(3 * kPi) == Approx(kPi).margin(1e-14));
  CHECK(fidpose::wrapAngle(1.5 * kPi) == Approx(-0.5 * kPi).margin(1e-15));
  CHECK(fidpose::wrapAngle(-1.5 * kPi) == Approx(0.5 * kPi).margin(1e-15));
  CHECK(fidpose::wrapAngle(0.3 + 4 * kPi) == Approx(0.3).margin(1e-14));
  CHECK(fidpose::wrapAngle(-0.1) == Approx(-0.1).margin(1e-15));
}

TEST_CASE("pose errors of hand-made estimates", "[metrology]") {
  SECTION("a yaw offset across pi and a position offset") {
    const Vector3d t_true(0.1, -0.2, 1.5);
    const fidpose::Pose T_true = fidpose::makePose(fidpose::expSO3({0, 0, 3.0}), t_true);
    // Yaw 3.3 rad is reported as 3.3 - 2 pi; the difference must still be +0.3.
    const fidpose::Pose T_est =
        fidpose::makePose(fidpose::expSO3({0, 0, 3.3}), t_true + Vector3d(1e-3, -2e-3, 3e-3));
    const fidpose::PoseErrors e = fidpose::comparePoses(T_true, T_est);
    CHECK((e.position_error_m - Vector3d(1e-3, -2e-3, 3e-3)).norm() < 1e-15);
    CHECK(e.position_error_norm_m == Approx(std::sqrt(14.0) * 1e-3).epsilon(1e-12));
    CHECK(e.euler_error_rad[0] == Approx(0.0).margin(1e-12));
    CHECK(e.euler_error_rad[1] == Approx(0.0).margin(1e-12));
    CHECK(e.euler_error_rad[2] == Approx(0.3).epsilon(1e-12));
    CHECK(e.rotation_angle_rad == Approx(0.3).epsilon(1e-12));
    // DESIGN convention: t_true - t_est and rotvec(R_true R_est^T) = rotvec(Rz(-0.3)).
    Vector6d expected;
    expected << -1e-3, 2e-3, -3e-3, 0.0, 0.0, -0.3;
    CHECK((e.error - expected).norm() < 1e-12);
  }
  SECTION("known ZYX angle offsets") {
    const fidpose::Pose T_true = fidpose::makePose(rotationZyx(0.1, -0.2, 0.5), Vector3d(0, 0, 1));
    const fidpose::Pose T_est = fidpose::makePose(rotationZyx(0.12, -0.21, 0.53), Vector3d(0, 0, 1));
    const fidpose::PoseErrors e = fidpose::comparePoses(T_true, T_est);
    CHECK((e.euler_error_rad - Vector3d(0.02, -0.01, 0.03)).norm() < 1e-12);
    CHECK(e.position_error_norm_m == 0.0);
  }
  SECTION("roll from -3.1 to 3.1 is an error of 6.2 - 2 pi") {
    const fidpose::Pose T_true = fidpose::makePose(rotationZyx(-3.1, 0.0, 0.0), Vector3d::Zero());
    const fidpose::Pose T_est = fidpose::makePose(rotationZyx(3.1, 0.0, 0.0), Vector3d::Zero());
    const fidpose::PoseErrors e = fidpose::comparePoses(T_true, T_est);
    CHECK(e.euler_error_rad[0] == Approx(-0.083185307179586).epsilon(1e-10));
    CHECK(e.rotation_angle_rad == Approx(0.083185307179586).epsilon(1e-10));
  }
}

TEST_CASE("NEES and 95 percent hits of an error in its covariance", "[metrology]") {
  Vector6d sigmas;
  sigmas << 1e-3, 2e-3, 3e-3, 0.01, 0.02, 0.03;
  const Matrix6d cov = diagonalCovariance(sigmas);
  SECTION("diagonal covariance: NEES is the sum of squared normalised errors") {
    Vector6d e;
    e << 1e-3, -4e-3, 0.0, 0.01, 0.05, 0.0;  // normalised 1, -2, 0, 1, 2.5, 0
    const fidpose::CovarianceCheck c = fidpose::checkCovariance(e, cov);
    REQUIRE(c.nees);
    CHECK(*c.nees == Approx(12.25).epsilon(1e-12));
    CHECK(*c.inside_95_ellipsoid);
    const bool expected_hits[6] = {true, false, true, true, false, true};
    for (std::size_t i = 0; i < 6; ++i) {
      REQUIRE(c.inside_95_interval[i]);
      CHECK(*c.inside_95_interval[i] == expected_hits[i]);
    }
    e[4] = 0.052;  // 2.6 sigma: NEES 12.76, outside the ellipsoid
    const fidpose::CovarianceCheck outside = fidpose::checkCovariance(e, cov);
    CHECK(*outside.nees == Approx(12.76).epsilon(1e-12));
    CHECK_FALSE(*outside.inside_95_ellipsoid);
  }
  SECTION("correlated position block") {
    Matrix6d c = cov;
    c.topLeftCorner<2, 2>() << 4e-6, 2e-6, 2e-6, 2e-6;  // inverse 1/4 [2 -2; -2 4] 1e6
    Vector6d e = Vector6d::Zero();
    e.head<2>() << 1e-3, 1e-3;
    CHECK(*fidpose::checkCovariance(e, c).nees == Approx(0.5).epsilon(1e-10));
  }
  SECTION("a singular or broken covariance gives no NEES") {
    const Vector6d e = Vector6d::Constant(1e-3);
    Matrix6d singular = cov;
    singular(5, 5) = 0.0;
    const fidpose::CovarianceCheck c = fidpose::checkCovariance(e, singular);
    CHECK_FALSE(c.nees);
    CHECK_FALSE(c.inside_95_ellipsoid);
    CHECK_FALSE(c.inside_95_interval[5]);
    CHECK(c.inside_95_interval[0]);
    Matrix6d nearly = cov;
    nearly(5, 5) = 1e-30;
    CHECK_FALSE(fidpose::checkCovariance(e, nearly).nees);
    Matrix6d rank5 = Matrix6d::Zero();  // full diagonal, rank 5: two identical axes
    rank5.topLeftCorner<2, 2>().setConstant(1e-6);
    rank5.bottomRightCorner<4, 4>() = 1e-4 * Eigen::Matrix4d::Identity();
    CHECK_FALSE(fidpose::checkCovariance(e, rank5).nees);
    Matrix6d with_nan = cov;
    with_nan(1, 2) = with_nan(2, 1) = std::nan("");
    CHECK_FALSE(fidpose::checkCovariance(e, with_nan).nees);
    Matrix6d asymmetric = cov;
    asymmetric(0, 1) = 1e-6;
    CHECK_FALSE(fidpose::checkCovariance(e, asymmetric).nees);
    Matrix6d indefinite = cov;
    indefinite(3, 3) = -1e-4;
    CHECK_FALSE(fidpose::checkCovariance(e, indefinite).nees);
  }
}

TEST_CASE("Euler angle Jacobian matches central differences", "[metrology]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-1.4, 1.4);
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix3d R = rotationZyx(angle(rng), pitch(rng), angle(rng));
    const std::optional<Matrix3d> J = fidpose::eulerZyxJacobian(R);
    REQUIRE(J);
    const double h = 1e-6;
    Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      const Vector3d d = h * Vector3d::Unit(k);
      const Vector3d plus = fidpose::eulerZyxVector(fidpose::expSO3(d) * R);
      const Vector3d minus = fidpose::eulerZyxVector(fidpose::expSO3(-d) * R);
      for (int i = 0; i < 3; ++i) numeric(i, k) = fidpose::wrapAngle(plus[i] - minus[i]) / (2 * h);
    }
    REQUIRE((numeric - *J).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, J->cwiseAbs().maxCoeff()));
  }
  CHECK_FALSE(fidpose::eulerZyxJacobian(rotationZyx(0.3, kPi / 2, 0.2)));
}

TEST_CASE("covariance propagated to reported per-axis sigmas", "[metrology]") {
  Vector6d sigmas;
  sigmas << 1e-3, 2e-3, 3e-3, 0.01, 0.02, 0.03;
  const Matrix6d cov = diagonalCovariance(sigmas);
  SECTION("at identity the Euler sigmas are the rotation sigmas") {
    const auto s = fidpose::propagateToReportedErrors(fidpose::Pose::Identity(), cov);
    REQUIRE(s);
    CHECK((s->position_m - Vector3d(1e-3, 2e-3, 3e-3)).norm() < 1e-15);
    CHECK((s->euler_rad - Vector3d(0.01, 0.02, 0.03)).norm() < 1e-15);
  }
  SECTION("a 90 degree yaw swaps the roll and pitch sigmas") {
    // J = [cos, sin, 0; -sin, cos, 0; 0, 0, 1] at yaw pi/2, pitch 0: roll sees ry, pitch sees rx.
    const auto s = fidpose::propagateToReportedErrors(
        fidpose::makePose(rotationZyx(0, 0, kPi / 2), Vector3d::Zero()), cov);
    REQUIRE(s);
    CHECK(s->euler_rad[0] == Approx(0.02).epsilon(1e-12));
    CHECK(s->euler_rad[1] == Approx(0.01).epsilon(1e-12));
    CHECK(s->euler_rad[2] == Approx(0.03).epsilon(1e-12));
  }
  SECTION("invalid input") {
    CHECK_FALSE(fidpose::propagateToReportedErrors(
        fidpose::makePose(rotationZyx(0, -kPi / 2, 0), Vector3d::Zero()), cov));
    Matrix6d negative = cov;
    negative(2, 2) = -1.0;
    CHECK_FALSE(fidpose::propagateToReportedErrors(fidpose::Pose::Identity(), negative));
  }
}

TEST_CASE("propagated reported covariance agrees with a Monte Carlo of sampled poses", "[metrology]") {
  // A correlated 6x6 covariance, sampled as the DESIGN convention reads it: t_true = t_est + d_t,
  // R_true = exp(d_r) R_est.
  Matrix6d A;
  A << 1.0, 0.2, 0.0, 0.1, 0.0, 0.0,  //
      0.0, 1.5, 0.3, 0.0, 0.2, 0.0,   //
      0.0, 0.0, 2.0, 0.0, 0.0, 0.3,   //
      0.0, 0.0, 0.0, 1.0, 0.4, -0.3,  //
      0.0, 0.0, 0.0, 0.0, 0.8, 0.5,   //
      0.0, 0.0, 0.0, 0.0, 0.0, 1.2;
  Matrix6d scale = Matrix6d::Identity();
  scale.topLeftCorner<3, 3>() *= 2e-3;
  scale.bottomRightCorner<3, 3>() *= 5e-3;
  const Matrix6d L = scale * A.transpose();
  const Matrix6d cov = L * L.transpose();
  const fidpose::Pose T_est = fidpose::makePose(rotationZyx(0.3, 0.7, -2.0), Vector3d(0.2, -0.1, 2.0));
  const auto s = fidpose::propagateToReportedErrors(T_est, cov);
  REQUIRE(s);

  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 40000;
  Vector6d sum = Vector6d::Zero();
  Matrix6d sum_outer = Matrix6d::Zero();
  for (int i = 0; i < n; ++i) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z[k] = normal(rng);
    const Vector6d d = L * z;
    const fidpose::Pose T_true =
        fidpose::makePose(fidpose::expSO3(d.tail<3>()) * T_est.linear(), T_est.translation() + d.head<3>());
    const fidpose::PoseErrors e = fidpose::comparePoses(T_true, T_est);
    Vector6d reported;
    reported << e.position_error_m, e.euler_error_rad;
    sum += reported;
    sum_outer += reported * reported.transpose();
  }
  const Vector6d mean = sum / n;
  const Matrix6d sample = (sum_outer - n * mean * mean.transpose()) / (n - 1);
  const Matrix6d& predicted = s->reported_covariance;
  for (int i = 0; i < 6; ++i) {
    // Sample sigma within 3 % (sampling noise ~0.4 %, linearisation ~1 % at these sigmas).
    CHECK(std::sqrt(sample(i, i)) == Approx(std::sqrt(predicted(i, i))).epsilon(0.03));
    for (int j = 0; j < i; ++j) {
      const double rho_sample = sample(i, j) / std::sqrt(sample(i, i) * sample(j, j));
      const double rho_predicted = predicted(i, j) / std::sqrt(predicted(i, i) * predicted(j, j));
      CHECK(rho_sample == Approx(rho_predicted).margin(0.03));
    }
  }
  CHECK((s->euler_rad - predicted.diagonal().tail<3>().cwiseSqrt()).norm() < 1e-15);
}
