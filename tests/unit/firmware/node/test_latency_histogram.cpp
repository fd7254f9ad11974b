// SPDX-License-Identifier: Apache-2.0
// The fixed latency histogram: percentiles within one bin of the exact ones.
#include <catch2/catch.hpp>

#include "firmware/node/latency_histogram.hpp"

using fidpose::node::LatencyHistogram;

TEST_CASE("histogram percentiles lie within a bin of the exact ones", "[firmware_node][stats]") {
  LatencyHistogram h;
  CHECK(h.percentileUs(0.5) == -1);
  for (int us = 1; us <= 1000; ++us) h.add(us * 5);  // 5 us .. 5 ms, uniform
  CHECK(h.count() == 1000);
  CHECK(h.percentileUs(0.5) >= 2500);
  CHECK(h.percentileUs(0.5) <= 2510);
  CHECK(h.percentileUs(0.99) >= 4950);
  CHECK(h.percentileUs(0.99) <= 4960);
  CHECK(h.maxUs() == 5000);
  h.add(50'000);
  h.add(5'000'000);  // beyond 1 s: the last bin reports the maximum
  CHECK(h.percentileUs(1.0) == 5'000'000);
  LatencyHistogram other;
  other.add(20'500);
  h.merge(other);
  CHECK(h.count() == 1003);
  h.clear();
  CHECK(h.count() == 0);
  CHECK(h.percentileUs(0.99) == -1);
}
