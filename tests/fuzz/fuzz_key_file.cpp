// SPDX-License-Identifier: Apache-2.0
// The key file parser (platform/crypto/key_file.hpp parseKeyText) on arbitrary text: never crashes; a key
// it accepts has a permitted length; a refusal leaves the key held before.
#include "fuzz_input.hpp"
#include "platform/crypto/key_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose::platform;
  static const std::uint8_t kPrevious[kMinKeyBytes] = {1, 2, 3};
  HmacKey key;
  FUZZ_CHECK(key.set(kPrevious).ok());
  const fidpose::Status status = parseKeyText(fidpose::fuzz::asText(data, size), &key);
  if (status.ok()) {
    FUZZ_CHECK(key.bytes().size() >= kMinKeyBytes && key.bytes().size() <= kMaxKeyBytes);
  } else {
    FUZZ_CHECK(key.bytes().size() == kMinKeyBytes && key.bytes()[0] == 1 && key.bytes()[2] == 3);
  }
  return 0;
}
