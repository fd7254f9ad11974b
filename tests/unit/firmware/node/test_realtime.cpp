// SPDX-License-Identifier: Apache-2.0
// Real-time settings: a refused setting leaves a warning naming the config key and the errno; RSS reads.
#include <catch2/catch.hpp>

#include <pthread.h>

#include <string>

#include "firmware/node/realtime.hpp"

using namespace fidpose::node;

TEST_CASE("a refused CPU affinity warns naming the key and the reason", "[firmware_node][realtime]") {
  std::string warnings;
  // No machine this runs on has CPU 1023.
  CHECK_FALSE(applyThreadScheduling(pthread_self(), "test", 0, 1023, &warnings));
  CHECK(warnings.find("pipeline.cpu 1023 refused: ") != std::string::npos);
  std::string none;
  CHECK(applyThreadScheduling(pthread_self(), "test", 0, -1, &none));
  CHECK(none.empty());
}

TEST_CASE("the resident set size is read from proc", "[firmware_node][realtime]") {
  const long long rss = residentBytes();
  CHECK(rss > 1024 * 1024);
  CHECK(rss < (1LL << 40));
}
