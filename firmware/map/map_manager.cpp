#include "firmware/map/map_manager.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "fidpose/map_upload_t.hpp"
#include "firmware/map/map_store.hpp"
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

}  // namespace

class MapManagerImpl {
 public:
  Status init(const MapManagerConfig& config, MarkerMap* active, std::int32_t* version);
  UploadVerdict verify(std::span<const std::uint8_t> bytes);
  void handle(std::span<const std::uint8_t> bytes, map_ack_t* ack);
  bool take(MarkerMap* active, std::int32_t* version);

  std::string last_error_;
  std::string warning_;

 private:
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
  std::string store_text_;                ///< the store file being written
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
  store_text_.reserve(4096);

  std::string error;
  const Status key = platform::loadKeyFile(config.key_path, &key_, &error, &warning_);
  if (!key.ok()) return fail(key, "map manager: " + error);

  bool found = false;
  std::int64_t seq = 0;
  const Status stored = readMapStore(config.store_path, active, &candidate_, &seq, &found, &error);
  if (!stored.ok()) return fail(stored, error);
  if (!found) {
    seq = 0;
    if (config.initial_map_path.empty()) {
      active->clear();
    } else {
      std::string text;
      if (!platform::readTextFile(config.initial_map_path, &text, &error)) {
        return fail(Status::failure(StatusCode::kIoError, "initial map cannot be read"),
                    "initial map: " + error);
      }
      const MapParseError parsed = parseMarkerMap(text, active, &candidate_);
      if (!parsed.ok()) {
        return fail(Status::failure(parsed.code, "initial map does not read"),
                    "initial map '" + config.initial_map_path + "': " + parsed.message);
      }
    }
  }
  if (active->version() > INT32_MAX) {
    return fail(Status::failure(StatusCode::kInvalidArgument, "map version over INT32_MAX"),
                "map manager: the map's version is over 2147483647");
  }
  last_seq_ = seq;
  version_.store(static_cast<std::int32_t>(active->version()));
  *version = version_.load();
  {
    const std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_ready_ = false;
  }
  initialised_ = true;
  return Status::success();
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
    store_text_ = encodeMapStore(candidate_, message_.sender_seq);
    const platform::FileWriteResult written =
        store_text_.empty()
            ? platform::FileWriteResult{platform::FileStep::kWrite, EINVAL}
            : platform::replaceFileAtomically(
                  config_.store_path,
                  {reinterpret_cast<const std::uint8_t*>(store_text_.data()), store_text_.size()});
    if (!written.ok()) {
      const char* name = strerrorname_np(written.error_number);
      verdict = UploadVerdict::refuse(map_ack_t::REASON_STORAGE_FAILED, "store: %s the file failed: %s",
                                      platform::fileStepName(written.failed_step), name ? name : "?");
    }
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

}  // namespace fidpose::node
