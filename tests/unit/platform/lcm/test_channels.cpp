// SPDX-License-Identifier: Apache-2.0
#include "platform/lcm/channels.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace fidpose;
using namespace fidpose::platform;

TEST_CASE("an empty prefix gives the design's channel names", "[platform_lcm][channels]") {
  ChannelNames names;
  REQUIRE(makeChannelNames("", &names).ok());
  CHECK(names.pose == "FIDPOSE_POSE");
  CHECK(names.detections == "FIDPOSE_DETECTIONS");
  CHECK(names.health == "FIDPOSE_HEALTH");
  CHECK(names.image == "FIDPOSE_IMAGE");
  CHECK(names.map_upload == "FIDPOSE_MAP_UPLOAD");
  CHECK(names.map_ack == "FIDPOSE_MAP_ACK");
}

TEST_CASE("a prefix is joined with an underscore", "[platform_lcm][channels]") {
  ChannelNames names;
  REQUIRE(makeChannelNames("CHASER_2", &names).ok());
  CHECK(names.pose == "CHASER_2_FIDPOSE_POSE");
  CHECK(names.map_ack == "CHASER_2_FIDPOSE_MAP_ACK");
  REQUIRE(makeChannelNames(std::string(kMaxChannelPrefixLength, 'a'), &names).ok());
  CHECK(names.health == std::string(kMaxChannelPrefixLength, 'a') + "_FIDPOSE_HEALTH");
}

TEST_CASE("bad prefixes are refused and leave the names unchanged", "[platform_lcm][channels]") {
  ChannelNames names;
  REQUIRE(makeChannelNames("NODE1", &names).ok());
  for (const std::string& bad :
       {std::string(kMaxChannelPrefixLength + 1, 'a'), std::string("1NODE"), std::string("_NODE"),
        std::string("NODE_"), std::string("NODE.1"), std::string("NO DE"), std::string("NODE*"),
        std::string("NODE-1"), std::string("N\xc3\xa9"), std::string("NO\0DE", 5)}) {
    INFO("prefix '" << bad << "'");
    const Status s = makeChannelNames(bad, &names);
    CHECK(s.code == StatusCode::kInvalidArgument);
    CHECK(s.detail != nullptr);
    CHECK(validateChannelPrefix(bad).code == StatusCode::kInvalidArgument);
  }
  CHECK(names.pose == "NODE1_FIDPOSE_POSE");
}
