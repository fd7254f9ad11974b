// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/map_manager.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "fidpose/map_upload_t.hpp"
#include "firmware/map/map_config_files.hpp"
#include "firmware/map/map_store_files.hpp"
#include "firmware/map/token_bucket.hpp"
#include "firmware/map/upload_map.hpp"
#include "map/map_yaml.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/key_file.hpp"
#include "platform/crypto/map_keys.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/files/text_file.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"
#include "platform/thread/pi_mutex.hpp"

namespace fidpose::node {
namespace {

/// Appends one line to the warnings (which may already hold a line without its newline).
void addWarning(std::string* warnings, const std::string& line) {
  if (!warnings->empty() && warnings->back() != '\n') warnings->push_back('\n');
  *warnings += line;
  warnings->push_back('\n');
}

}  // namespace

std::size_t maxUploadBytes(std::size_t max_markers) { return platform::mapUploadEncodedSize(max_markers); }

class MapManagerImpl {
 public:
  MapManagerImpl() { bucket_.init(10, 10, platform::monotonicNs()); }
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  UploadVerdict verify(std::span<const std::uint8_t> bytes, int* slot);
  bool handle(std::span<const std::uint8_t> bytes, map_ack_t* ack, std::int64_t now_ns);
  bool take(MarkerMap* active, std::int32_t* version);
  Status loadKeys(const MapManagerConfig& config);
  [[nodiscard]] const std::string& storeWriteError() const { return store_.lastWriteError(); }

  std::string last_error_;
  std::string warning_;
  std::atomic<bool> store_fell_back_{false};
  std::atomic<bool> store_in_doubt_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<int> keys_loaded_{0};

 private:
  Status loadStore(MarkerMap* active, std::string* error);
  Status loadInitialMap(MarkerMap* active, std::string* error);
  bool storedUploadUsable(std::span<const std::uint8_t> bytes, MarkerMap* map);
  void writeStore(std::span<const std::uint8_t> bytes, int slot, UploadVerdict* verdict);
  /// Every key slot's sequence raised to at least the store's floor of its key id.
  void raiseToFloors();

  Status fail(Status status, std::string text) {
    last_error_ = std::move(text);
    return status;
  }

  /// An ack for the upload `bytes` before its verdict: the node id, the echoed header, the digest.
  void startAck(std::span<const std::uint8_t> bytes, map_ack_t* ack) const;

  MapManagerConfig config_;
  std::size_t max_upload_bytes_ = 0;
  platform::MapKeyRing keys_;
  bool initialised_ = false;

  std::mutex bucket_mutex_;  ///< guards bucket_
  TokenBucket bucket_;

  std::mutex handle_mutex_;  ///< one upload at a time (held by handle only)
  map_upload_t message_;     ///< decode scratch
  MarkerMap candidate_;      ///< the upload being checked
  MapStore store_;           ///< two generations on disk, the replay floors
  /// sender_seq of the last upload accepted under each key slot (at least the store's floor of its key id).
  std::array<std::int64_t, platform::kMaxMapKeys> last_seq_{};
  std::atomic<std::int32_t> version_{0};  ///< version of the newest accepted map (in use or pending)

  /// Guards pending_*. The frame path only try_locks it; priority-inheriting all the same, as every lock
  /// the real-time thread shares is.
  platform::PiMutex pending_mutex_;
  MarkerMap pending_;
  bool pending_ready_ = false;
  std::int32_t pending_version_ = 0;
};

Status MapManagerImpl::init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version) {
  last_error_.clear();
  warning_.clear();
  initialised_ = false;
  if (active == nullptr || version == nullptr) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "null active map or version"),
                "map manager: null active map or version");
  }
  if (config.max_markers == 0 || config.max_markers > static_cast<std::size_t>(map_upload_t::MAX_MARKERS)) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "max_markers outside 1..MAX_MARKERS"),
                "map manager: max_markers " + std::to_string(config.max_markers) + " outside 1..1024");
  }
  if (active->capacity() != config.max_markers) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "active map capacity is not max_markers"),
                "map manager: the active map must be init()ed with max_markers (" +
                    std::to_string(config.max_markers) + ") capacity");
  }
  if (config.node_id <= 0 || config.max_acks_per_s < 1 || config.max_acks_per_s > 1000) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "node_id or max_acks_per_s out of range"),
                "map manager: node_id must be > 0 and max_acks_per_s in 1..1000");
  }
  if (config.store_path.empty()) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "no store path"), "map manager: no store path");
  }
  config_ = config;
  max_upload_bytes_ = maxUploadBytes(config.max_markers);
  bucket_.init(config.max_acks_per_s, config.max_acks_per_s, platform::monotonicNs());
  if (!candidate_.init(config.max_markers).ok() || !pending_.init(config.max_markers).ok()) {
    return fail(Status::failure(StatusCode::kCapacityExceeded, "cannot allocate the maps"),
                "map manager: cannot allocate the maps");
  }
  message_.markers.reserve(config.max_markers);

  // The keys first: the store's uploads are verified again under them.
  const Status keys = loadKeys(config);
  if (!keys.ok()) return keys;

  std::string error;
  const Status stored = loadStore(active, &error);
  if (!stored.ok()) return fail(stored, error);
  if (active->version() > INT32_MAX) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "map version over INT32_MAX"),
                "map manager: the map's version is over 2147483647");
  }
  last_seq_.fill(0);
  raiseToFloors();
  version_.store(static_cast<std::int32_t>(active->version()));
  *version = version_.load();
  {
    const std::lock_guard<platform::PiMutex> lock(pending_mutex_);
    pending_ready_ = false;
  }
  initialised_ = true;
  return Status::success();
}

Status MapManagerImpl::loadKeys(const MapManagerConfig& config) {
  keys_.clear();
  keys_loaded_ = 0;
  std::string error;
  if (!config.key_path.empty()) {
    const Status s = keys_.load(config.key_id, config.key_path, &error);
    if (!s.ok()) return fail(s, "map.key: " + error);
  }
  if (!config.next_key_path.empty()) {
    const Status s = keys_.load(config.next_key_id, config.next_key_path, &error);
    if (!s.ok()) return fail(s, "map.next_key: " + error);
  }
  keys_loaded_ = static_cast<int>(keys_.size());
  return Status::success();
}

Status MapManagerImpl::loadStore(MarkerMap* active, std::string* error) {
  store_.init(config_.store_path, config_.store_syscalls);
  if (config_.store_provision_auto && config_.store_syscalls == nullptr) {
    // A bench's store may start absent: its folder too, with missing parents (the store creates one level).
    std::string note;
    if (const Status folder = prepareStoreFolder(config_.store_path, true, &note, error); !folder.ok())
      return folder;
    if (!note.empty()) addWarning(&warning_, note);
  }
  const StoredUploadCheck check = [](void* user, std::span<const std::uint8_t> bytes) {
    MapManagerImpl* self = static_cast<MapManagerImpl*>(user);
    return self->storedUploadUsable(bytes, &self->candidate_);
  };
  MapStoreLoad load;
  Status s = store_.load(check, this, &load, error);
  if (s.code == StatusCode::kNotFound && config_.store_provision_auto) {
    // A bench's explicit choice (map.store_provision: auto): an absent store starts empty, floor 0.
    s = store_.provision(SequenceFloors{}, false, nullptr, error);
    if (!s.ok()) return s;
    addWarning(&warning_,
               "map store '" + config_.store_path + "' provisioned empty (map.store_provision: auto)");
    s = store_.load(check, this, &load, error);
  }
  if (!s.ok()) return s;
  if (config_.store_syscalls == nullptr) {
    std::string note, why;
    if (!prepareStoreFolder(config_.store_path, false, &note, &why).ok())
      addWarning(&warning_, why + ": every upload will be refused");
  }
  store_fell_back_.store(load.fell_back);
  if (load.fell_back) {
    addWarning(&warning_, "map store: started from generation " + std::to_string(load.in_use.generation) +
                              "; the other generation is not usable: " + load.note);
  }
  if (load.in_use.upload.empty()) return loadInitialMap(active, error);
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(load.in_use.upload.data()),
                                            load.in_use.upload.size());
  if (!storedUploadUsable(bytes, &candidate_) || message_.sender_seq != load.in_use.upload_seq ||
      message_.key_id != load.in_use.upload_key_id) {
    *error = "map store '" + config_.store_path + "': generation " + std::to_string(load.in_use.generation) +
             ": its header disagrees with its upload";
    return Status::failure(StatusCode::kParseError, "map store header disagrees with its upload");
  }
  active->swap(candidate_);
  return Status::success();
}

Status MapManagerImpl::loadInitialMap(MarkerMap* active, std::string* error) {
  if (config_.initial_map_path.empty()) {
    active->clear();
    return Status::success();
  }
  return loadMapFile(config_.initial_map_path, active, &candidate_, error);
}

bool MapManagerImpl::storedUploadUsable(std::span<const std::uint8_t> bytes, MarkerMap* map) {
  // An upload's checks but its sequence and version: the store's floors stand for its sequence, and its
  // version is the one it had when accepted. Its signature is checked again: the file proves nothing.
  // A key since removed from the config (revoked) no longer vouches for it.
  if (bytes.size() > max_upload_bytes_ ||
      platform::authenticateMapUpload(keys_, config_.node_id, bytes).result !=
          platform::MapUploadAuth::kVerified ||
      !platform::decodeChecked(bytes, max_upload_bytes_, &message_).ok() || message_.version <= 0) {
    return false;
  }
  return markerMapFromUpload(message_, map).accepted();
}

void MapManagerImpl::writeStore(std::span<const std::uint8_t> bytes, int slot, UploadVerdict* verdict) {
  *verdict = store_.write(bytes, keys_.keyId(slot), message_.sender_seq);
  // A refused write may have raised the floor on the disk already (MapStore::write): it holds here too.
  raiseToFloors();
  store_in_doubt_.store(store_.inDoubt());
}

void MapManagerImpl::raiseToFloors() {
  for (std::size_t slot = 0; slot < keys_.size(); ++slot) {
    const std::int64_t floor = store_.floors().floorOf(keys_.keyId(static_cast<int>(slot)));
    last_seq_[slot] = std::max(last_seq_[slot], floor);
  }
}

UploadVerdict MapManagerImpl::verify(std::span<const std::uint8_t> bytes, int* slot) {
  *slot = -1;
  // Length and counts first: they cost nothing, and they bound the HMAC's work by map.max_markers.
  if (bytes.size() > max_upload_bytes_) {
    return UploadVerdict::refuse(map_ack_t::REASON_TOO_LARGE, "%zu bytes, the node takes at most %zu",
                                 bytes.size(), max_upload_bytes_);
  }
  if (bytes.size() < platform::mapUploadEncodedSize(0)) {
    return UploadVerdict::refuse(map_ack_t::REASON_MALFORMED, "%zu bytes: truncated", bytes.size());
  }
  if (platform::lcmWireInt64(bytes.data()) != map_upload_t::getHash()) {
    return UploadVerdict::refuse(map_ack_t::REASON_MALFORMED, "not a map_upload_t v2 (fingerprint)");
  }
  if (const Status wire = platform::MessageRules<map_upload_t>::checkWire(bytes); !wire.ok()) {
    return UploadVerdict::refuse(wire.code == StatusCode::kCapacityExceeded ? map_ack_t::REASON_TOO_LARGE
                                                                            : map_ack_t::REASON_MALFORMED,
                                 "%s", wire.detail);
  }
  // The signature comes before anything else is read from the message, so that nothing unauthenticated
  // gets decoded or reaches the map checks. An unknown key_id and a wrong signature read the same.
  const platform::MapUploadCheck check = platform::authenticateMapUpload(keys_, config_.node_id, bytes);
  if (check.result != platform::MapUploadAuth::kVerified &&
      check.result != platform::MapUploadAuth::kWrongNode) {
    return UploadVerdict::refuse(map_ack_t::REASON_BAD_SIGNATURE, "signature does not verify");
  }
  *slot = check.slot;
  if (check.result == platform::MapUploadAuth::kWrongNode) {
    return UploadVerdict::refuse(map_ack_t::REASON_WRONG_NODE, "signed for node %d, this is node %d",
                                 static_cast<int>(check.header.node_id), static_cast<int>(config_.node_id));
  }
  const Status decoded = platform::decodeChecked(bytes, max_upload_bytes_, &message_);
  if (!decoded.ok()) {
    return UploadVerdict::refuse(decoded.code == StatusCode::kCapacityExceeded ? map_ack_t::REASON_TOO_LARGE
                                                                               : map_ack_t::REASON_MALFORMED,
                                 "%s", decoded.detail);
  }
  if (message_.version <= 0) {
    return UploadVerdict::refuse(map_ack_t::REASON_INVALID_VALUES, "version %d: must be > 0",
                                 static_cast<int>(message_.version));
  }
  const std::int64_t last_seq = last_seq_[static_cast<std::size_t>(check.slot)];
  if (message_.sender_seq <= last_seq) {
    return UploadVerdict::refuse(map_ack_t::REASON_STALE_SEQUENCE, "sender_seq %lld not above %lld",
                                 static_cast<long long>(message_.sender_seq),
                                 static_cast<long long>(last_seq));
  }
  if (message_.version <= version_.load()) {
    return UploadVerdict::refuse(map_ack_t::REASON_STALE_VERSION, "version %d not above %d in use",
                                 static_cast<int>(message_.version), static_cast<int>(version_.load()));
  }
  return markerMapFromUpload(message_, &candidate_);
}

void MapManagerImpl::startAck(std::span<const std::uint8_t> bytes, map_ack_t* ack) const {
  *ack = map_ack_t{};
  ack->utime = platform::monotonicNs() / 1000;
  ack->node_id = config_.node_id;
  platform::MapUploadHeader header;
  if (platform::readMapUploadHeader(bytes, &header)) {
    ack->sender_seq = header.sender_seq;
    ack->version = header.version;
  }
  if (bytes.size() <= max_upload_bytes_) {
    platform::Digest256 digest{};
    if (platform::sha256(bytes, &digest))
      std::copy(digest.begin(), digest.end(), std::begin(ack->upload_sha256));
  }
}

bool MapManagerImpl::handle(std::span<const std::uint8_t> bytes, map_ack_t* ack, std::int64_t now_ns) {
  startAck(bytes, ack);
  std::unique_lock<std::mutex> busy(handle_mutex_, std::try_to_lock);
  UploadVerdict verdict;
  int slot = -1;
  if (!busy.owns_lock()) {
    verdict = UploadVerdict::refuse(map_ack_t::REASON_BUSY, "an upload is being handled");
  } else if (!initialised_) {
    verdict = UploadVerdict::refuse(map_ack_t::REASON_BUSY, "map manager not initialised");
  } else {
    verdict = verify(bytes, &slot);
  }
  if (verdict.accepted()) writeStore(bytes, slot, &verdict);
  if (verdict.accepted()) {
    last_seq_[static_cast<std::size_t>(slot)] = message_.sender_seq;
    version_.store(message_.version);
    const std::lock_guard<platform::PiMutex> lock(pending_mutex_);
    pending_.swap(candidate_);
    pending_version_ = message_.version;
    pending_ready_ = true;
  }
  // Every upload is verified (a flood of refusals must not keep a valid upload from being checked), but
  // only the rate lets refusals be answered: an accepted upload, which needs a key and a fresh sequence, is
  // always acked and takes a token when there is one.
  {
    const std::lock_guard<std::mutex> lock(bucket_mutex_);
    if (!bucket_.take(now_ns) && !verdict.accepted()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
  }
  ack->accepted = verdict.accepted();
  ack->reason = verdict.reason;
  ack->active_version = version_.load();
  platform::setMapAckReasonText(
      verdict.accepted() ? std::string_view("accepted") : std::string_view(verdict.text), ack);
  // Signed only with a key the sender has shown it holds (the upload verified under it).
  if (slot >= 0) (void)platform::signMapAck(keys_.key(slot), keys_.keyId(slot), ack);
  return true;
}

bool MapManagerImpl::take(MarkerMap* active, std::int32_t* version) {
  std::unique_lock<platform::PiMutex> lock(pending_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !pending_ready_) return false;
  active->swap(pending_);
  *version = pending_version_;
  pending_ready_ = false;
  return true;
}

MapManager::MapManager() : impl_(std::make_unique<MapManagerImpl>()) {}
MapManager::~MapManager() = default;

Status MapManager::init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version) {
  return impl_->init(config, active, version);
}

bool MapManager::handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack) {
  return impl_->handle(bytes, ack, platform::monotonicNs());
}

bool MapManager::handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack, std::int64_t now_ns) {
  return impl_->handle(bytes, ack, now_ns);
}

bool MapManager::takePending(MarkerMap* active, std::int32_t* version) {
  return impl_->take(active, version);
}

std::string_view MapManager::lastError() const { return impl_->last_error_; }

std::string_view MapManager::warning() const { return impl_->warning_; }

std::string_view MapManager::lastStoreError() const { return impl_->storeWriteError(); }

bool MapManager::storeFellBack() const { return impl_->store_fell_back_.load(); }

bool MapManager::storeInDoubt() const { return impl_->store_in_doubt_.load(); }

std::uint64_t MapManager::uploadsDropped() const { return impl_->dropped_.load(std::memory_order_relaxed); }

int MapManager::keysLoaded() const { return impl_->keys_loaded_.load(); }

}  // namespace fidpose::node
