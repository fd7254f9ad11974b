#include "platform/crypto/hmac_sha256.hpp"

#include <climits>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

namespace fidpose::platform {

bool hmacSha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> message, Digest256* tag) {
  tag->fill(0);
  if (key.size() > static_cast<std::size_t>(INT_MAX)) return false;
  // OpenSSL wants a non-null key pointer even for an empty key.
  static const std::uint8_t kEmpty = 0;
  const std::uint8_t* key_data = key.empty() ? &kEmpty : key.data();
  unsigned int length = 0;
  const unsigned char* out = HMAC(EVP_sha256(), key_data, static_cast<int>(key.size()), message.data(),
                                  message.size(), tag->data(), &length);
  if (out == nullptr || length != kSha256Bytes) {
    tag->fill(0);
    return false;
  }
  return true;
}

bool sha256(std::span<const std::uint8_t> message, Digest256* digest) {
  digest->fill(0);
  unsigned int length = 0;
  if (EVP_Digest(message.data(), message.size(), digest->data(), &length, EVP_sha256(), nullptr) != 1 ||
      length != kSha256Bytes) {
    digest->fill(0);
    return false;
  }
  return true;
}

bool constantTimeEqual(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

void wipeSecret(std::span<std::uint8_t> bytes) {
  if (!bytes.empty()) OPENSSL_cleanse(bytes.data(), bytes.size());
}

}  // namespace fidpose::platform
