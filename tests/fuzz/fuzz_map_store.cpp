// The map store decoder (firmware/map/map_store.hpp) on arbitrary text: never crashes; a refusal leaves
// the map and sequence held and names the rule broken; a store it accepts is written again
// (encodeMapStore) and decodes to the same map and sequence.
//
// First byte even: the rest is a store's text. Odd: the rest is a map's text (a mutated store rarely
// keeps its map_sha256 right, so this way the decoder's checks past the digest see varied maps): a map
// that reads is stored (encodeMapStore, sequence from the first byte) and decoded again.
#include <string>

#include "firmware/map/map_store.hpp"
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
  if (size == 0) return 0;
  const std::string_view text_in = fuzz::asText(data + 1, size - 1);
  std::int64_t seq = -7;
  std::string error;
  if (data[0] % 2 == 1) {
    if (!parseMarkerMap(text_in, &maps.map, &maps.scratch).ok()) return 0;
    seq = std::int64_t{data[0]} << 40;
  } else {
    const Status status = node::decodeMapStore(text_in, &maps.map, &maps.scratch, &seq, &error);
    if (status.ok()) FUZZ_CHECK(seq >= 0);
    if (!status.ok()) {
      FUZZ_CHECK(!error.empty());
      FUZZ_CHECK(maps.map.size() == 0 && seq == -7);
      return 0;
    }
  }
  const std::string text = node::encodeMapStore(maps.map, seq);
  FUZZ_CHECK(!text.empty());
  std::int64_t seq_again = -7;
  const Status again = node::decodeMapStore(text, &maps.again, &maps.again_scratch, &seq_again, &error);
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(seq_again == seq);
  FUZZ_CHECK(maps.again == maps.map);
  return 0;
}
