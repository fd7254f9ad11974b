// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/status.hpp"
#include "platform/crypto/key_file.hpp"
#include "platform/lcm/map_messages.hpp"

namespace fidpose::platform {

/// Keys a node holds at once: the current one and the next (during a rotation).
inline constexpr std::size_t kMaxMapKeys = 2;

/// The map upload keys of a node, each known by its key id (map_upload_t.key_id, > 0). Fixed size; the
/// keys are wiped when the ring is destroyed or cleared.
///
///     MapKeyRing keys;
///     keys.load(1, "credential:map-key", &error);        // map.key_id, map.key
///     keys.load(2, "/etc/fidpose/map-next.key", &error);  // map.next_key_id, map.next_key
///     const MapUploadCheck check = authenticateMapUpload(keys, node_id, bytes);
class MapKeyRing {
 public:
  /// Reads the key file `spec` (a path, or credential:NAME: see resolveKeyFilePath) as key `key_id`.
  /// kInvalidArgument when key_id <= 0, already held, or the ring is full; loadKeyFile's failures
  /// otherwise (a key file open to group or others, or not the euid's, included). `error` names the file.
  Status load(std::int32_t key_id, const std::string& spec, std::string* error);
  /// Adds `bytes` as key `key_id` (as load, without a file).
  Status add(std::int32_t key_id, std::span<const std::uint8_t> bytes);
  /// Wipes every key.
  void clear();

  /// The slot (0..size()-1) of key `key_id`, -1 when the ring does not hold it.
  [[nodiscard]] int slotOf(std::int32_t key_id) const;
  [[nodiscard]] const HmacKey& key(int slot) const { return keys_[static_cast<std::size_t>(slot)]; }
  [[nodiscard]] std::int32_t keyId(int slot) const { return ids_[static_cast<std::size_t>(slot)]; }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  std::array<HmacKey, kMaxMapKeys> keys_;
  std::array<std::int32_t, kMaxMapKeys> ids_{};
  std::size_t size_ = 0;
};

/// What authenticateMapUpload found.
enum class MapUploadAuth : std::uint8_t {
  kVerified,      ///< signed by a key of the ring, for this node
  kNotAnUpload,   ///< too short or not map_upload_t's fingerprint (nothing read)
  kBadSignature,  ///< key_id not in the ring, or the signature does not verify (one outcome: no probing)
  kWrongNode,     ///< signed by a key of the ring, but for another node_id
};

/// The outcome of authenticateMapUpload and the wire header it read.
struct MapUploadCheck {
  MapUploadAuth result = MapUploadAuth::kNotAnUpload;
  int slot = -1;             ///< the key's slot in the ring when the signature verified, else -1
  MapUploadHeader header{};  ///< the fixed fields (meaningful unless kNotAnUpload)
};

/// Authenticates the encoded map_upload_t `encoded` for node `node_id`: the key its key_id names in
/// `keys`, verifyMapUpload with it, then its node_id. An unknown key_id costs an HMAC all the same (with a
/// throwaway key), so its refusal takes as long as a wrong signature's. Reads the received bytes only;
/// checks neither lengths nor counts (do those first, they are cheaper). Allocates nothing. This is what
/// the node runs on every upload and the store on the upload bytes it kept.
MapUploadCheck authenticateMapUpload(const MapKeyRing& keys, std::int32_t node_id,
                                     std::span<const std::uint8_t> encoded);

}  // namespace fidpose::platform
