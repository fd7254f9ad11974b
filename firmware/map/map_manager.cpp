#include "firmware/map/map_manager.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "fidpose/map_upload_t.hpp"
#include "firmware/map/map_store_files.hpp"
#include "firmware/map/upload_map.hpp"
#include "map/map_yaml.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "platform/crypto/key_file.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/files/text_file.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"
#include "platform/store/atomic_file.hpp"

namespace fidpose::node {
namespace {

// Offsets of the fixed fields of an encoded map_upload_t (map_upload_t.lcm, big-endian, in field order
// after the 8-byte fingerprint): utime, sender_seq, key_id, version, num_markers.
constexpr std::size_t kSenderSeqOffset = 16;
constexpr std::size_t kKeyIdOffset = 24;
constexpr std::size_t kVersionOffset = 28;
constexpr std::size_t kHeaderBytes = 36;

/// Appends one line to the warnings (which may already hold a line without its newline).
void addWarning(std::string* warnings, const std::string& line) {
  if (!warnings->empty() && warnings->back() != '\n') warnings->push_back('\n');
  *warnings += line;
  warnings->push_back('\n');
}

}  // namespace

class MapManagerImpl {
 public:
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  UploadVerdict verify(std::span<const std::uint8_t> bytes);
  void handle(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  bool take(MarkerMap* active, std::int32_t* version);

  std::string last_error_;
  std::string warning_;
  std::atomic<bool> store_fell_back_{false};
  std::atomic<bool> store_in_doubt_{false};

 private:
  Status loadStore(MarkerMap* active, std::string* error);
  Status loadInitialMap(MarkerMap* active, std::string* error);
  bool storedUploadUsable(std::span<const std::uint8_t> bytes, MarkerMap* map);
  void writeStore(std::span<const std::uint8_t> bytes, UploadVerdict* verdict);

  Status fail(Status status, std::string text) {
    last_error_ = std::move(text);
    return status;
  }

  MapManagerConfig config_;
  platform::HmacKey key_;
  bool initialised_ = false;

  std::mutex handle_mutex_;               ///< one upload at a time (held by handle only)
  map_upload_t message_;                  ///< decode scratch
  MarkerMap candidate_;                   ///< the upload being checked
  MapStore store_;                        ///< two generations on disk, the replay floors
  std::int64_t last_seq_ = 0;             ///< sender_seq of the last accepted upload (or the store's)
  std::atomic<std::int32_t> version_{0};  ///< version of the newest accepted map (in use or pending)

  std::mutex pending_mutex_;  ///< guards pending_*; the frame path only try_locks it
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
  if (config.max_upload_bytes < platform::mapUploadEncodedSize(0)) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "max_upload_bytes below an empty upload"),
                "map manager: max_upload_bytes " + std::to_string(config.max_upload_bytes) +
                    " is smaller than an upload without markers");
  }
  if (config.store_path.empty()) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "no store path"), "map manager: no store path");
  }
  config_ = config;
  if (!candidate_.init(config.max_markers).ok() || !pending_.init(config.max_markers).ok()) {
    return fail(Status::failure(StatusCode::kCapacityExceeded, "cannot allocate the maps"),
                "map manager: cannot allocate the maps");
  }
  message_.markers.reserve(config.max_markers);

  std::string error;
  const Status key = platform::loadKeyFile(config.key_path, &key_, &error, &warning_);
  if (!key.ok()) return fail(key, "map manager: " + error);

  const Status stored = loadStore(active, &error);
  if (!stored.ok()) return fail(stored, error);
  if (active->version() > INT32_MAX) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "map version over INT32_MAX"),
                "map manager: the map's version is over 2147483647");
  }
  last_seq_ = store_.floors().floorOf(config_.key_id);
  version_.store(static_cast<std::int32_t>(active->version()));
  *version = version_.load();
  {
    const std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_ready_ = false;
  }
  initialised_ = true;
  return Status::success();
}

Status MapManagerImpl::loadStore(MarkerMap* active, std::string* error) {
  store_.init(config_.store_path, config_.store_syscalls);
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
    addWarning(&warning_, "map store '" + config_.store_path + "' provisioned empty (map.store_provision: auto)");
    s = store_.load(check, this, &load, error);
  }
  if (!s.ok()) return s;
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
  std::string text;
  if (!platform::readTextFile(config_.initial_map_path, &text, error)) {
    *error = "initial map: " + *error;
    return Status::failure(StatusCode::kIoError, "initial map cannot be read");
  }
  const MapParseError parsed = parseMarkerMap(text, active, &candidate_);
  if (!parsed.ok()) {
    *error = "initial map '" + config_.initial_map_path + "': " + parsed.message;
    return Status::failure(parsed.code, "initial map does not read");
  }
  return Status::success();
}

bool MapManagerImpl::storedUploadUsable(std::span<const std::uint8_t> bytes, MarkerMap* map) {
  // An upload's checks but its sequence and version: the store's floors stand for its sequence, and its
  // version is the one it had when accepted. Its signature is checked again: the file proves nothing.
  if (bytes.size() > config_.max_upload_bytes || bytes.size() < kHeaderBytes ||
      platform::lcmWireInt64(bytes.data()) != map_upload_t::getHash() ||
      platform::lcmWireInt32(bytes.data() + kKeyIdOffset) != config_.key_id ||
      !platform::verifyMapUpload(key_, bytes) ||
      !platform::decodeChecked(bytes, config_.max_upload_bytes, &message_).ok() || message_.version <= 0) {
    return false;
  }
  return markerMapFromUpload(message_, map).accepted();
}

void MapManagerImpl::writeStore(std::span<const std::uint8_t> bytes, UploadVerdict* verdict) {
  *verdict = store_.write(bytes, message_.key_id, message_.sender_seq);
  // A refused write may have raised the floor on the disk already (MapStore::write): it holds here too.
  last_seq_ = std::max(last_seq_, store_.floors().floorOf(config_.key_id));
  store_in_doubt_.store(store_.inDoubt());
}

UploadVerdict MapManagerImpl::verify(std::span<const std::uint8_t> bytes) {
  if (bytes.size() > config_.max_upload_bytes) {
    return UploadVerdict::refuse(map_ack_t::REASON_TOO_LARGE, "%zu bytes, the node takes at most %zu",
                                 bytes.size(), config_.max_upload_bytes);
  }
  if (bytes.size() < platform::mapUploadEncodedSize(0)) {
    return UploadVerdict::refuse(map_ack_t::REASON_MALFORMED, "%zu bytes: truncated", bytes.size());
  }
  if (platform::lcmWireInt64(bytes.data()) != map_upload_t::getHash()) {
    return UploadVerdict::refuse(map_ack_t::REASON_MALFORMED, "not a map_upload_t (fingerprint)");
  }
  // The signature comes before anything else is read from the message, so that nothing unauthenticated
  // gets decoded or reaches the map checks.
  const std::int32_t key_id = platform::lcmWireInt32(bytes.data() + kKeyIdOffset);
  if (key_id != config_.key_id) {
    return UploadVerdict::refuse(map_ack_t::REASON_BAD_SIGNATURE, "unknown key_id %d",
                                 static_cast<int>(key_id));
  }
  if (!platform::verifyMapUpload(key_, bytes)) {
    return UploadVerdict::refuse(map_ack_t::REASON_BAD_SIGNATURE, "signature does not match");
  }
  const Status decoded = platform::decodeChecked(bytes, config_.max_upload_bytes, &message_);
  if (!decoded.ok()) {
    return UploadVerdict::refuse(decoded.code == StatusCode::kCapacityExceeded ? map_ack_t::REASON_TOO_LARGE
                                                                               : map_ack_t::REASON_MALFORMED,
                                 "%s", decoded.detail);
  }
  if (message_.version <= 0) {
    return UploadVerdict::refuse(map_ack_t::REASON_INVALID_VALUES, "version %d: must be > 0",
                                 static_cast<int>(message_.version));
  }
  if (message_.sender_seq <= last_seq_) {
    return UploadVerdict::refuse(map_ack_t::REASON_STALE_SEQUENCE, "sender_seq %lld not above %lld",
                                 static_cast<long long>(message_.sender_seq),
                                 static_cast<long long>(last_seq_));
  }
  if (message_.version <= version_.load()) {
    return UploadVerdict::refuse(map_ack_t::REASON_STALE_VERSION, "version %d not above %d in use",
                                 static_cast<int>(message_.version), static_cast<int>(version_.load()));
  }
  return markerMapFromUpload(message_, &candidate_);
}

void MapManagerImpl::handle(std::span<const std::uint8_t> bytes, map_ack_t* ack) {
  *ack = map_ack_t{};
  ack->utime = platform::monotonicNs() / 1000;
  if (bytes.size() >= kHeaderBytes && platform::lcmWireInt64(bytes.data()) == map_upload_t::getHash()) {
    ack->sender_seq = platform::lcmWireInt64(bytes.data() + kSenderSeqOffset);
    ack->version = platform::lcmWireInt32(bytes.data() + kVersionOffset);
  }
  std::unique_lock<std::mutex> busy(handle_mutex_, std::try_to_lock);
  UploadVerdict verdict;
  if (!busy.owns_lock()) {
    verdict = UploadVerdict::refuse(map_ack_t::REASON_BUSY, "an upload is being handled");
  } else if (!initialised_) {
    verdict = UploadVerdict::refuse(map_ack_t::REASON_BUSY, "map manager not initialised");
  } else {
    verdict = verify(bytes);
  }
  if (verdict.accepted()) {
    writeStore(bytes, &verdict);
  }
  if (verdict.accepted()) {
    last_seq_ = message_.sender_seq;
    version_.store(message_.version);
    const std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_.swap(candidate_);
    pending_version_ = message_.version;
    pending_ready_ = true;
  }
  ack->accepted = verdict.accepted();
  ack->reason = verdict.reason;
  ack->active_version = version_.load();
  platform::setMapAckReasonText(
      verdict.accepted() ? std::string_view("accepted") : std::string_view(verdict.text), ack);
}

bool MapManagerImpl::take(MarkerMap* active, std::int32_t* version) {
  std::unique_lock<std::mutex> lock(pending_mutex_, std::try_to_lock);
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

void MapManager::handleUpload(std::span<const std::uint8_t> bytes, map_ack_t* ack) {
  impl_->handle(bytes, ack);
}

bool MapManager::takePending(MarkerMap* active, std::int32_t* version) {
  return impl_->take(active, version);
}

std::string_view MapManager::lastError() const { return impl_->last_error_; }

std::string_view MapManager::warning() const { return impl_->warning_; }

bool MapManager::storeFellBack() const { return impl_->store_fell_back_.load(); }

bool MapManager::storeInDoubt() const { return impl_->store_in_doubt_.load(); }

}  // namespace fidpose::node
