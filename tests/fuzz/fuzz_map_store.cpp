// SPDX-License-Identifier: Apache-2.0
// The map store's generation decoder (firmware/map/map_store.hpp) on arbitrary bytes: never crashes; a
// refusal leaves the generation held and names the rule broken; a generation it accepts is written again
// (encodeStoreGeneration) and decodes to an equal one.
//
// First byte even: the rest is a generation file's bytes. Odd: the rest is an upload's bytes (a mutated
// file rarely keeps its digests right, so this way the encoder and the decoder's checks past the digests
// see varied uploads and floors): it is stored as a generation with floors drawn from the first bytes, and
// decoded again.
#include <string>

#include "firmware/map/map_store.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  if (size == 0) return 0;
  const std::string_view rest = fuzz::asText(data + 1, size - 1);
  node::StoreGeneration held;
  held.generation = 77;
  held.upload = "held";
  node::StoreGeneration generation = held;
  std::string error;
  if (data[0] % 2 == 1) {
    generation = node::StoreGeneration{};
    generation.generation = 1 + (data[0] >> 1);
    generation.floors.raiseAll(std::int64_t{data[0]} << 20);
    if (!rest.empty()) {
      generation.upload = std::string(rest);
      generation.upload_key_id = 1 + rest[0] % 4;
      generation.upload_seq = (std::int64_t{data[0]} << 20) + static_cast<unsigned char>(rest[0]);
      (void)generation.floors.raise(generation.upload_key_id, generation.upload_seq);
    }
  } else {
    const Status status = node::decodeStoreGeneration(rest, &generation, &error);
    if (!status.ok()) {
      FUZZ_CHECK(!error.empty());
      FUZZ_CHECK(generation == held);
      return 0;
    }
    FUZZ_CHECK(generation.generation >= 1);
    FUZZ_CHECK(generation.upload.empty() == (generation.upload_seq == 0 && generation.upload_key_id == 0));
    if (!generation.upload.empty()) {
      FUZZ_CHECK(generation.floors.floorOf(generation.upload_key_id) >= generation.upload_seq);
    }
  }
  const std::string bytes = node::encodeStoreGeneration(generation);
  FUZZ_CHECK(!bytes.empty());
  node::StoreGeneration again;
  FUZZ_CHECK(node::decodeStoreGeneration(bytes, &again, &error).ok());
  FUZZ_CHECK(again == generation);
  return 0;
}
