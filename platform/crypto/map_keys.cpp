// SPDX-License-Identifier: Apache-2.0
#include "platform/crypto/map_keys.hpp"

#include "platform/crypto/map_upload_signature.hpp"

namespace fidpose::platform {
namespace {

/// The key an unknown key_id is "verified" with, so that its refusal costs an HMAC too. Never accepted.
const HmacKey& throwawayKey() {
  static const HmacKey* key = [] {
    static HmacKey k;
    const std::array<std::uint8_t, kMinKeyBytes> bytes{};
    (void)k.set(bytes);
    return &k;
  }();
  return *key;
}

}  // namespace

Status MapKeyRing::load(std::int32_t key_id, const std::string& spec, std::string* error) {
  if (key_id <= 0 || slotOf(key_id) >= 0 || size_ == kMaxMapKeys) {
    *error = "key id " + std::to_string(key_id) + ": must be > 0 and name one key (at most two keys)";
    return Status::failure(StatusCode::kInvalidArgument, "key id not > 0, repeated, or too many keys");
  }
  std::string path;
  const Status resolved = resolveKeyFilePath(spec, &path, error);
  if (!resolved.ok()) return resolved;
  const Status loaded = loadKeyFile(path, &keys_[size_], error);
  if (!loaded.ok()) return loaded;
  ids_[size_] = key_id;
  ++size_;
  return Status::success();
}

Status MapKeyRing::add(std::int32_t key_id, std::span<const std::uint8_t> bytes) {
  if (key_id <= 0 || slotOf(key_id) >= 0 || size_ == kMaxMapKeys) {
    return Status::failure(StatusCode::kInvalidArgument, "key id not > 0, repeated, or too many keys");
  }
  const Status set = keys_[size_].set(bytes);
  if (!set.ok()) return set;
  ids_[size_] = key_id;
  ++size_;
  return Status::success();
}

void MapKeyRing::clear() {
  for (HmacKey& key : keys_) key.clear();
  ids_.fill(0);
  size_ = 0;
}

int MapKeyRing::slotOf(std::int32_t key_id) const {
  for (std::size_t i = 0; i < size_; ++i) {
    if (ids_[i] == key_id) return static_cast<int>(i);
  }
  return -1;
}

MapUploadCheck authenticateMapUpload(const MapKeyRing& keys, std::int32_t node_id,
                                     std::span<const std::uint8_t> encoded) {
  MapUploadCheck check;
  if (!readMapUploadHeader(encoded, &check.header)) return check;
  const int slot = keys.slotOf(check.header.key_id);
  const HmacKey& key = slot >= 0 ? keys.key(slot) : throwawayKey();
  const bool verified = verifyMapUpload(key, encoded) && slot >= 0;
  if (!verified) {
    check.result = MapUploadAuth::kBadSignature;
    return check;
  }
  check.slot = slot;
  check.result = check.header.node_id == node_id ? MapUploadAuth::kVerified : MapUploadAuth::kWrongNode;
  return check;
}

}  // namespace fidpose::platform
