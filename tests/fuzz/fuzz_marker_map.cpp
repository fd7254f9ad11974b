// SPDX-License-Identifier: Apache-2.0
// The marker map reader (map/map_yaml.hpp) on arbitrary text: never crashes; on failure the map is
// untouched and the error says why; a map it accepts is written back (writeMarkerMap) and reads again as
// the same map (the writer's shortest round-trip digits).
#include <cstring>
#include <string>

#include "fuzz_input.hpp"
#include "map/map_yaml.hpp"

namespace {

constexpr std::size_t kCapacity = 64;

struct Maps {
  fidpose::MarkerMap map, scratch, again, again_scratch;
  Maps() {
    FUZZ_CHECK(map.init(kCapacity).ok() && scratch.init(kCapacity).ok());
    FUZZ_CHECK(again.init(kCapacity).ok() && again_scratch.init(kCapacity).ok());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  static Maps maps;
  maps.map.clear();
  const ParseError error = parseMarkerMap(fuzz::asText(data, size), &maps.map, &maps.scratch);
  FUZZ_CHECK(std::memchr(error.message, '\0', sizeof error.message) != nullptr);
  if (!error.ok()) {
    FUZZ_CHECK(error.message[0] != '\0');
    FUZZ_CHECK(maps.map.size() == 0);
    return 0;
  }
  const std::string text = formatMarkerMap(maps.map);
  FUZZ_CHECK(!text.empty());
  const ParseError again = parseMarkerMap(text, &maps.again, &maps.again_scratch);
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(maps.again == maps.map);
  return 0;
}
