// SPDX-License-Identifier: Apache-2.0
// The node's config reader (firmware/node/node_config.hpp) on arbitrary text: never crashes; a refusal
// leaves the config as it was and names the key.
#include <string>

#include "firmware/node/node_config.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  node::NodeConfig config;
  config.map.store_path = "untouched";
  const ParseError parsed = node::parseNodeConfig(fuzz::asText(data, size), "/base", &config);
  if (!parsed.ok()) {
    FUZZ_CHECK(parsed.message[0] != '\0');
    FUZZ_CHECK(config.map.store_path == "untouched");
  }
  return 0;
}
