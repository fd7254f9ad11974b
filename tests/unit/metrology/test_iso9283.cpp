// SPDX-License-Identifier: Apache-2.0
#include "metrology/iso9283.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "geometry/rotation_conversions.hpp"

using Eigen::Vector3d;
using fidpose::Vector6d;

namespace {
fidpose::Pose poseFromZyx(const Vector3d& t, double roll_x, double pitch_y, double yaw_z) {
  fidpose::EulerZyx e;
  e.roll_x = roll_x;
  e.pitch_y = pitch_y;
  e.yaw_z = yaw_z;
  return fidpose::makePose(fidpose::rotationFromEulerZyx(e), t);
}

Vector6d v6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v;
}
}  // namespace

TEST_CASE("ISO 9283 accuracy and repeatability of three attained poses", "[metrology]") {
  const Vector3d t_c(0.5, -0.2, 1.2);
  const double yaw_c = 3.1;  // near pi: one attained yaw wraps to the negative side
  const fidpose::Pose commanded = poseFromZyx(t_c, 0.0, 0.0, yaw_c);
  // Offsets in mm (1, 1, 5), (3, 1, 5), (2, 4, 5): barycentre offset (2, 2, 5), so AP_P = sqrt(33) mm.
  // Distances from the barycentre: sqrt(2), sqrt(2), 2, so lbar = (2 sqrt(2) + 2) / 3 and
  // S_l = sqrt((2 ((sqrt(2) - 2) / 3)^2 + (2 (2 - sqrt(2)) / 3)^2) / 2) = (2 - sqrt(2)) / sqrt(3).
  // Angles: roll +0.01 each (AP_a 0.01, RP_a 0); pitch 0, +0.003, -0.003 (S 0.003); yaw +0.02, +0.06
  // (wraps), -0.02: AP_c 0.02, S_c = sqrt((0 + 0.04^2 + 0.04^2) / 2) = 0.04.
  const std::vector<fidpose::Pose> attained = {
      poseFromZyx(t_c + 1e-3 * Vector3d(1, 1, 5), 0.01, 0.0, yaw_c + 0.02),
      poseFromZyx(t_c + 1e-3 * Vector3d(3, 1, 5), 0.01, 0.003, yaw_c + 0.06),
      poseFromZyx(t_c + 1e-3 * Vector3d(2, 4, 5), 0.01, -0.003, yaw_c - 0.02),
  };
  const auto r = fidpose::iso9283PoseCharacteristics(commanded, attained);
  REQUIRE(r);
  CHECK(r->count == 3);
  CHECK((r->barycentre_m - (t_c + 1e-3 * Vector3d(2, 2, 5))).norm() < 1e-15);
  CHECK((r->ap_xyz_m - 1e-3 * Vector3d(2, 2, 5)).norm() < 1e-15);
  CHECK(r->ap_p_m == Approx(std::sqrt(33.0) * 1e-3).epsilon(1e-12));
  const double l_bar = (2 * std::sqrt(2.0) + 2) / 3 * 1e-3;
  const double s_l = (2 - std::sqrt(2.0)) / std::sqrt(3.0) * 1e-3;
  CHECK(r->l_bar_m == Approx(l_bar).epsilon(1e-12));
  CHECK(r->s_l_m == Approx(s_l).epsilon(1e-10));
  CHECK(r->rp_l_m == Approx(l_bar + 3 * s_l).epsilon(1e-10));
  CHECK(r->ap_abc_rad[0] == Approx(0.01).epsilon(1e-10));
  CHECK(r->ap_abc_rad[1] == Approx(0.0).margin(1e-14));
  CHECK(r->ap_abc_rad[2] == Approx(0.02).epsilon(1e-10));
  CHECK(r->rp_abc_rad[0] == Approx(0.0).margin(1e-13));
  CHECK(r->rp_abc_rad[1] == Approx(0.009).epsilon(1e-10));
  CHECK(r->rp_abc_rad[2] == Approx(0.12).epsilon(1e-10));
}

TEST_CASE("ISO 9283 needs at least two finite attained poses", "[metrology]") {
  const fidpose::Pose c = fidpose::Pose::Identity();
  CHECK_FALSE(fidpose::iso9283PoseCharacteristics(c, {}));
  CHECK_FALSE(fidpose::iso9283PoseCharacteristics(c, {c}));
  fidpose::Pose bad = c;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(fidpose::iso9283PoseCharacteristics(c, {c, bad}));
  CHECK(fidpose::iso9283PoseCharacteristics(c, {c, c}));
}

TEST_CASE("run-to-run repeatability as the Stewart paper's Table 3", "[metrology]") {
  // Per pose, per run: mean error [x, y, z, roll, pitch, yaw].
  const std::vector<std::vector<Vector6d>> means = {
      {v6(1, 0, -1, 0.10, 0, 0.0), v6(3, 0, 1, 0.20, 0, -0.05), v6(2, 0, 0, 0.15, 0, 0.05)},
      {v6(0, 1, 0, 0.3, 0.01, 0.1), v6(0.5, -1, 0, 0.3, 0.02, 0.1), v6(0.2, 0, 3, 0.3, 0.0, 0.0)},
  };
  const auto r = fidpose::runToRunRepeatability(means);
  REQUIRE(r);
  REQUIRE(r->range_by_pose.size() == 2);
  CHECK((r->range_by_pose[0] - v6(2, 0, 2, 0.1, 0, 0.1)).norm() < 1e-15);
  CHECK((r->range_by_pose[1] - v6(0.5, 2, 3, 0, 0.02, 0.1)).norm() < 1e-15);
  CHECK((r->worst - v6(2, 2, 3, 0.1, 0.02, 0.1)).norm() < 1e-15);
  const std::array<std::size_t, 6> worst_pose = {0, 1, 1, 0, 1, 0};  // yaw: a tie, the first pose
  CHECK(r->worst_pose == worst_pose);

  SECTION("invalid input") {
    CHECK_FALSE(fidpose::runToRunRepeatability({}));
    CHECK_FALSE(fidpose::runToRunRepeatability({{v6(1, 1, 1, 1, 1, 1)}}));
    std::vector<std::vector<Vector6d>> with_nan = means;
    with_nan[1][2][3] = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(fidpose::runToRunRepeatability(with_nan));
  }
}
