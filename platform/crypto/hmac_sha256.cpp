// SPDX-License-Identifier: Apache-2.0
#include "platform/crypto/hmac_sha256.hpp"

#include <climits>

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/params.h>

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

bool hmacSha256Parts(std::span<const std::uint8_t> key, std::span<const std::span<const std::uint8_t>> parts,
                     Digest256* tag) {
  tag->fill(0);
  static const std::uint8_t kEmpty = 0;
  EVP_MAC* mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  if (mac == nullptr) return false;
  EVP_MAC_CTX* context = EVP_MAC_CTX_new(mac);
  char digest_name[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest_name, 0),
                               OSSL_PARAM_construct_end()};
  bool ok = context != nullptr &&
            EVP_MAC_init(context, key.empty() ? &kEmpty : key.data(), key.size(), params) == 1;
  for (const std::span<const std::uint8_t> part : parts) {
    if (!ok) break;
    ok = part.empty() || EVP_MAC_update(context, part.data(), part.size()) == 1;
  }
  std::size_t length = 0;
  ok = ok && EVP_MAC_final(context, tag->data(), &length, tag->size()) == 1 && length == kSha256Bytes;
  EVP_MAC_CTX_free(context);
  EVP_MAC_free(mac);
  if (!ok) tag->fill(0);
  return ok;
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
