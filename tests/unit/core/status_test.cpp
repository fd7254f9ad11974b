// SPDX-License-Identifier: Apache-2.0
#include "core/status.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <iterator>
#include <set>
#include <string>

namespace fidpose {
namespace {

constexpr StatusCode kAllCodes[] = {
    StatusCode::kOk,          StatusCode::kInvalidArgument, StatusCode::kCapacityExceeded,
    StatusCode::kNotFound,    StatusCode::kDegenerate,      StatusCode::kNotConverged,
    StatusCode::kParseError,  StatusCode::kTimeout,         StatusCode::kIoError,
    StatusCode::kUnavailable, StatusCode::kRefused,
};

}  // namespace

TEST_CASE("Status tells success from failure and keeps its static reason", "[core]") {
  SECTION("a default status is success with no detail") {
    const Status s;
    CHECK(s.ok());
    CHECK(s.code == StatusCode::kOk);
    CHECK(s.detail == nullptr);
  }
  SECTION("success() is ok") {
    CHECK(Status::success().ok());
    CHECK(Status::success().detail == nullptr);
  }
  SECTION("failure() is not ok and keeps code and detail") {
    static const char kWhat[] = "image wider than the limits";
    const Status s = Status::failure(StatusCode::kCapacityExceeded, kWhat);
    CHECK_FALSE(s.ok());
    CHECK(s.code == StatusCode::kCapacityExceeded);
    CHECK(s.detail == kWhat);  // the same static string, not a copy
  }
  SECTION("every failure code is not ok") {
    for (StatusCode c : kAllCodes) {
      if (c == StatusCode::kOk) continue;
      CHECK_FALSE(Status::failure(c, "x").ok());
    }
  }
}

TEST_CASE("statusMessage names every code distinctly", "[core]") {
  std::set<std::string> seen;
  for (StatusCode c : kAllCodes) {
    const char* msg = statusMessage(c);
    REQUIRE(msg != nullptr);
    CHECK(std::strlen(msg) > 0);
    CHECK(std::string(msg) != "unknown status");
    seen.insert(msg);
  }
  CHECK(seen.size() == std::size(kAllCodes));
  CHECK(std::string(statusMessage(StatusCode::kOk)) == "ok");
  CHECK(std::string(statusMessage(StatusCode::kCapacityExceeded)) == "capacity exceeded");
  SECTION("an out-of-range code gets a fallback, not a crash") {
    CHECK(std::string(statusMessage(static_cast<StatusCode>(200))) == "unknown status");
  }
}

}  // namespace fidpose
