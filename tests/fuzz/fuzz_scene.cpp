// SPDX-License-Identifier: Apache-2.0
// The scene file reader (scenario/scene_file.hpp, on text/yaml.hpp and text/fields.hpp) on
// arbitrary text: never crashes, and a refusal names the problem.
#include "fuzz_input.hpp"
#include "scenario/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  SceneSpec spec;
  const ParseError error = parseSceneFile(fuzz::asText(data, size), &spec);
  if (!error.ok()) FUZZ_CHECK(!error.toString().empty());
  return 0;
}
