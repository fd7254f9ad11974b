// SPDX-License-Identifier: Apache-2.0
#include "metrology/influencing_params.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "geometry/so3.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSide = 0.1;

// A marker whose z axis points back at the camera (rotation pi about x), centred at `centre_C`, then
// tilted by `tilt` about the camera's y axis.
fidpose::Pose facingMarker(const Vector3d& centre_C, double tilt = 0.0) {
  const Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return fidpose::makePose(fidpose::expSO3({0.0, tilt, 0.0}) * flip, centre_C);
}

std::vector<fidpose::InfluencePoint> cornersOf(const fidpose::Pose& T_C_M) {
  std::vector<fidpose::InfluencePoint> points;
  fidpose::appendMarkerCorners(T_C_M, kSide, &points);
  return points;
}
}  // namespace

TEST_CASE("influencing parameters of a marker facing the camera", "[metrology]") {
  const std::vector<fidpose::InfluencePoint> points = cornersOf(facingMarker({0.0, 0.0, 1.0}));
  REQUIRE(points.size() == 4);
  const auto p = fidpose::influencingParameters(points);
  REQUIRE(p);
  const double radial = 0.05 * std::sqrt(2.0);  // every corner's offset from the optical axis
  CHECK(p->beta_rad == Approx(0.0).margin(1e-15));
  CHECK(p->alpha_rad == Approx(std::atan(radial / 1.0)).epsilon(1e-12));
  CHECK(p->long_z_m == Approx(0.0).margin(1e-15));
  CHECK(p->transv_x_m == Approx(kSide).epsilon(1e-12));
  CHECK(p->dist_bar_m == Approx(kSide / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(p->n_points == 4);
  CHECK(p->dist_bc_m == Approx(1.0).epsilon(1e-15));
  CHECK_FALSE(p->alpha2_rad);  // no velocities given
  CHECK_FALSE(p->alpha3_rad);
}

TEST_CASE("influencing parameters of an off-axis and of a tilted marker", "[metrology]") {
  SECTION("off axis: beta stays 0 while alpha grows") {
    const auto p = fidpose::influencingParameters(cornersOf(facingMarker({0.3, 0.0, 2.0})));
    REQUIRE(p);
    // Corners at x = 0.25 and 0.35, y = +-0.05, z = 2.
    const double alpha =
        0.5 * (std::atan(std::hypot(0.25, 0.05) / 2.0) + std::atan(std::hypot(0.35, 0.05) / 2.0));
    CHECK(p->beta_rad == Approx(0.0).margin(1e-15));
    CHECK(p->alpha_rad == Approx(alpha).epsilon(1e-12));
    CHECK(p->dist_bc_m == Approx(std::hypot(0.3, 2.0)).epsilon(1e-12));
  }
  SECTION("tilted by 30 degrees about y") {
    const double tilt = kPi / 6;
    const auto p = fidpose::influencingParameters(cornersOf(facingMarker({0.0, 0.0, 1.0}, tilt)));
    REQUIRE(p);
    CHECK(p->beta_rad == Approx(tilt).epsilon(1e-12));
    CHECK(p->long_z_m == Approx(kSide * std::sin(tilt)).epsilon(1e-12));
    CHECK(p->transv_x_m == Approx(kSide * std::cos(tilt)).epsilon(1e-12));
    CHECK(p->dist_bar_m == Approx(kSide / std::sqrt(2.0)).epsilon(1e-12));
  }
  SECTION("two markers: the means run over all corners") {
    std::vector<fidpose::InfluencePoint> points = cornersOf(facingMarker({0.0, 0.0, 1.0}));
    fidpose::appendMarkerCorners(facingMarker({0.0, 0.0, 1.2}, kPi / 6), kSide, &points);
    const auto p = fidpose::influencingParameters(points);
    REQUIRE(p);
    CHECK(p->n_points == 8);
    CHECK(p->beta_rad == Approx(kPi / 12).epsilon(1e-12));  // (0 + 30 degrees) / 2
    CHECK(p->long_z_m == Approx(0.2 + 0.5 * kSide * std::sin(kPi / 6)).epsilon(1e-12));
    CHECK(p->dist_bc_m == Approx(1.1).epsilon(1e-12));
  }
}

TEST_CASE("velocity angles alpha2 and alpha3", "[metrology]") {
  const Vector3d centre(0.0, 0.0, 1.0);
  std::vector<fidpose::InfluencePoint> points = cornersOf(facingMarker(centre));
  const double radial = 0.05 * std::sqrt(2.0);
  SECTION("rotation about the marker's vertical axis: tangential velocity along z_C") {
    for (auto& q : points) q.v_rotation_C = fidpose::tangentialVelocity({0.0, 0.2, 0.0}, centre, q.p_C);
    const auto p = fidpose::influencingParameters(points);
    REQUIRE(p->alpha2_rad);
    // v = (0, 0, -0.2 x): the angle to the projection line is that of the line to the optical axis.
    CHECK(*p->alpha2_rad == Approx(std::atan(radial)).epsilon(1e-12));
    CHECK_FALSE(p->alpha3_rad);
  }
  SECTION("points on the rotation axis do not count") {
    // Axis through the two corners at x = +0.05: only the corners at x = -0.05 move.
    for (auto& q : points)
      q.v_rotation_C = fidpose::tangentialVelocity({0.0, 1.0, 0.0}, {0.05, 0.0, 1.0}, q.p_C);
    const auto p = fidpose::influencingParameters(points);
    REQUIRE(p->alpha2_rad);
    CHECK(*p->alpha2_rad == Approx(std::atan(radial)).epsilon(1e-12));
  }
  SECTION("translation along the slide, parallel to x_C") {
    for (auto& q : points) q.v_translation_C = {0.01, 0.0, 0.0};
    const auto p = fidpose::influencingParameters(points);
    REQUIRE(p->alpha3_rad);
    // cos = |x| / |p| = 0.05 / sqrt(0.05^2 + 0.05^2 + 1).
    CHECK(*p->alpha3_rad == Approx(std::acos(0.05 / std::sqrt(1.005))).epsilon(1e-12));
    CHECK_FALSE(p->alpha2_rad);
  }
}

TEST_CASE("influencing parameters reject invalid points", "[metrology]") {
  CHECK_FALSE(fidpose::influencingParameters({}));
  std::vector<fidpose::InfluencePoint> points = cornersOf(facingMarker({0.0, 0.0, 1.0}));
  auto at_centre = points;
  at_centre[0].p_C.setZero();
  CHECK_FALSE(fidpose::influencingParameters(at_centre));
  auto zero_normal = points;
  zero_normal[1].n_C.setZero();
  CHECK_FALSE(fidpose::influencingParameters(zero_normal));
  auto with_nan = points;
  with_nan[2].v_translation_C.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(fidpose::influencingParameters(with_nan));
  CHECK(fidpose::influencingParameters(points));
}
