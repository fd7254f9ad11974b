// SPDX-License-Identifier: Apache-2.0
#include "metrology/correlation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace {
const double kNan = std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("Pearson r of exact and small hand-computed sets", "[metrology]") {
  const std::vector<double> x = {1.0, 2.0, 3.0, 4.0, 5.0};
  CHECK(*fidpose::pearson(x, {3.0, 5.0, 7.0, 9.0, 11.0}) == Approx(1.0).epsilon(1e-15));
  CHECK(*fidpose::pearson(x, {-3.0, -6.0, -9.0, -12.0, -15.0}) == Approx(-1.0).epsilon(1e-15));
  // Deviations (-1.5, -0.5, 0.5, 1.5) and (-1.5, 0.5, -0.5, 1.5): sxy = 4, sxx = syy = 5, r = 0.8.
  CHECK(*fidpose::pearson({1, 2, 3, 4}, {1, 3, 2, 4}) == Approx(0.8).epsilon(1e-14));
}

TEST_CASE("Pearson r skips not-available pairs and refuses degenerate input", "[metrology]") {
  // The remaining pairs are (1,1) (2,3) (3,2) (4,4): r = 0.8.
  CHECK(*fidpose::pearson({1, 2, kNan, 3, 4, 9}, {1, 3, 100, 2, 4, kNan}) == Approx(0.8).epsilon(1e-14));
  CHECK_FALSE(fidpose::pearson({1, 2, kNan}, {1, 2, 3}));             // 2 valid pairs
  CHECK_FALSE(fidpose::pearson({1, 2, 3}, {1, 2}));                   // lengths differ
  CHECK_FALSE(fidpose::pearson({0.1, 0.1, 0.1, 0.1}, {1, 2, 3, 4}));  // constant
  CHECK_FALSE(fidpose::pearson({1, 2, 3, 4}, {5, 5, 5, 5}));
  CHECK(fidpose::pearson({1, 2, 3}, {1, 2, 4}));  // 3 pairs are enough
}

TEST_CASE("correlation table picks the inverse when it correlates better and sorts by absolute r",
          "[metrology]") {
  const std::vector<double> re = {1, 3, 2, 4};
  // alpha: 1/alpha = 2 RE + 1 exactly, so the inverse has r = 1.
  const std::vector<double> alpha = {1.0 / 3, 1.0 / 7, 1.0 / 5, 1.0 / 9};
  // beta: deviations (1.625, -0.375, 0.625, -1.875) against (-1.5, 0.5, -0.5, 1.5):
  // sxy = -5.75, sxx = 6.6875, syy = 5.
  const std::vector<double> beta = {-1, -3, -2, -4.5};
  const std::vector<double> transv_x = {-1.5, -0.5, 0.5, 1.5};  // r = 0.8; 1/x = (-2/3, -2, 2, 2/3) has r = 0
  const std::vector<double> n_points = {kNan, 5, kNan, 7};
  const auto table = fidpose::correlationTable(
      {{"RE", re}, {"PE", {4, 2, 0, -2}}},
      {{"TransvX", transv_x}, {"Npoints", n_points}, {"beta", beta}, {"alpha", alpha}});
  REQUIRE(table);
  REQUIRE(table->size() == 2);
  const fidpose::CorrelationRow& row = (*table)[0];
  CHECK(row.quantity == "RE");
  REQUIRE(row.entries.size() == 4);
  CHECK(row.entries[0].label() == "1/alpha");
  CHECK(row.entries[0].inverse);
  CHECK(*row.entries[0].r == Approx(1.0).epsilon(1e-12));
  CHECK(row.entries[0].pairs == 4);
  CHECK(row.entries[1].label() == "beta");
  CHECK(*row.entries[1].r == Approx(-5.75 / std::sqrt(6.6875 * 5.0)).epsilon(1e-12));
  CHECK(row.entries[2].label() == "TransvX");
  CHECK_FALSE(row.entries[2].inverse);
  CHECK(*row.entries[2].r == Approx(0.8).epsilon(1e-12));
  CHECK(row.entries[3].parameter == "Npoints");  // two frames only: not available, last
  CHECK_FALSE(row.entries[3].r);
  // PE = 1 - 2 TransvX: r = -1 leads the row, the direct parameter kept (its inverse has r = 0).
  const fidpose::CorrelationRow& pe = (*table)[1];
  CHECK(pe.quantity == "PE");
  CHECK(pe.entries[0].label() == "TransvX");
  CHECK(*pe.entries[0].r == Approx(-1.0).epsilon(1e-12));
}

TEST_CASE("correlation table skips zero and not-available frames of an inverse", "[metrology]") {
  // y = 1/x where x is non-zero; at x = 0 the quantity is arbitrary and must not enter 1/x's r.
  const std::vector<double> x = {0.0, 1.0, 2.0, 4.0, kNan, 5.0};
  const std::vector<double> y = {7.0, 1.0, 0.5, 0.25, 3.0, 0.2};
  const auto table = fidpose::correlationTable({{"RU", y}}, {{"DistBar", x}});
  REQUIRE(table);
  const fidpose::CorrelationEntry& e = (*table)[0].entries[0];
  CHECK(e.label() == "1/DistBar");
  CHECK(e.pairs == 4);
  CHECK(*e.r == Approx(1.0).epsilon(1e-12));
  CHECK_FALSE(fidpose::correlationTable({{"RU", y}}, {{"DistBar", {1.0, 2.0}}}));
}
