// SPDX-License-Identifier: Apache-2.0
#include "metrology/error_stats.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

TEST_CASE("axis statistics of a short series", "[metrology]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("hand values with a not-available entry skipped") {
    // 1, -2, 3, 4: mean 1.5; deviations -0.5 -3.5 1.5 2.5, squares sum 21, /3 = 7; mean square 30/4.
    const auto s = fidpose::axisStats({1.0, -2.0, 3.0, nan, 4.0});
    REQUIRE(s);
    CHECK(s->count == 4);
    CHECK(s->mean == Approx(1.5).epsilon(1e-15));
    REQUIRE(s->std_dev);
    CHECK(*s->std_dev == Approx(std::sqrt(7.0)).epsilon(1e-15));
    CHECK(s->rms == Approx(std::sqrt(7.5)).epsilon(1e-15));
    CHECK(s->max_abs == 4.0);
    CHECK(s->min == -2.0);
    CHECK(s->max == 4.0);
  }
  SECTION("max |x| from a negative extreme") {
    const auto s = fidpose::axisStats({-5.0, 1.0});
    REQUIRE(s);
    CHECK(s->max_abs == 5.0);
    CHECK(*s->std_dev == Approx(std::sqrt(18.0)).epsilon(1e-15));
  }
  SECTION("a single value has no standard deviation") {
    const auto s = fidpose::axisStats({2.0, nan});
    REQUIRE(s);
    CHECK(s->count == 1);
    CHECK_FALSE(s->std_dev);
    CHECK(s->rms == 2.0);
  }
  SECTION("a large mean does not swamp the spread") {
    const auto s = fidpose::axisStats({1e8 + 1.0, 1e8 - 1.0, 1e8 + 1.0, 1e8 - 1.0});
    CHECK(*s->std_dev == Approx(std::sqrt(4.0 / 3.0)).epsilon(1e-9));
  }
  SECTION("no finite value") {
    CHECK_FALSE(fidpose::axisStats({}));
    CHECK_FALSE(fidpose::axisStats({nan, std::numeric_limits<double>::infinity()}));
  }
}

TEST_CASE("per-axis statistics of a vector series", "[metrology]") {
  const std::vector<Eigen::Vector3d> series = {{1.0, 0.0, -1.0}, {3.0, 0.0, 1.0}, {5.0, 0.0, 3.0}};
  const auto s = fidpose::perAxisStats(series);
  REQUIRE(s[0]);
  REQUIRE(s[1]);
  REQUIRE(s[2]);
  CHECK(s[0]->mean == Approx(3.0));
  CHECK(*s[0]->std_dev == Approx(2.0));
  CHECK(*s[1]->std_dev == 0.0);
  CHECK(s[2]->mean == Approx(1.0));
  CHECK(s[2]->rms == Approx(std::sqrt(11.0 / 3.0)));
  CHECK(s[2]->max_abs == 3.0);
}
