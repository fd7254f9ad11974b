// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/lcm_link.hpp"

#include <lcm/lcm.h>

#include "fidpose/detections_t.hpp"
#include "fidpose/health_t.hpp"
#include "fidpose/map_ack_t.hpp"
#include "fidpose/pose_t.hpp"
#include "platform/lcm/message_rules.hpp"

namespace fidpose::node {

LcmLink::~LcmLink() { close(); }

void LcmLink::close() {
  if (processing_lcm_ != nullptr && processing_lcm_ != lcm_) lcm_destroy(processing_lcm_);
  if (lcm_ != nullptr) lcm_destroy(lcm_);
  processing_lcm_ = nullptr;
  lcm_ = nullptr;
}

Status LcmLink::init(const std::string& url, const platform::ChannelNames& channels,
                     std::size_t max_image_bytes, std::string* error) {
  close();
  Status s = pose_encoder.init(platform::MessageRules<pose_t>::encodedSize());
  if (s.ok()) s = detections_encoder.init(platform::MessageRules<detections_t>::encodedSize());
  if (s.ok()) s = health_encoder.init(platform::MessageRules<health_t>::encodedSize());
  if (s.ok()) s = ack_encoder.init(platform::MessageRules<map_ack_t>::encodedSize());
  if (s.ok()) s = image_encoder.init(platform::imageEncodedSize(max_image_bytes > 0 ? max_image_bytes : 1));
  if (!s.ok()) {
    *error = "cannot size the LCM encode buffers";
    return s;
  }
  lcm_ = lcm_create(url.c_str());
  if (lcm_ == nullptr) {
    *error = "cannot open LCM at '" + url + "' (is there a multicast route? see firmware/README.md)";
    return Status::failure(StatusCode::kUnavailable, "lcm_create failed");
  }
  if (url.rfind("memq", 0) == 0) {
    processing_lcm_ = lcm_;
  } else {
    processing_lcm_ = lcm_create(url.c_str());
    if (processing_lcm_ == nullptr) {
      close();
      *error = "cannot open the processing thread's LCM instance at '" + url + "'";
      return Status::failure(StatusCode::kUnavailable, "lcm_create failed");
    }
  }
  channels_ = channels;
  return Status::success();
}

void LcmLink::onUpload(const void* rbuf, const char* /*channel*/, void* user) {
  auto* self = static_cast<LcmLink*>(user);
  const auto* buf = static_cast<const lcm_recv_buf_t*>(rbuf);
  if (self->upload_handler_ == nullptr) return;
  self->upload_handler_(
      std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(buf->data), buf->data_size),
      self->upload_user_);
}

Status LcmLink::subscribeMapUploads(UploadHandler handler, void* user, int queue_messages) {
  if (lcm_ == nullptr) return Status::failure(StatusCode::kUnavailable, "LCM not open");
  upload_handler_ = handler;
  upload_user_ = user;
  lcm_subscription_t* sub = lcm_subscribe(
      lcm_, channels_.map_upload.c_str(),
      [](const lcm_recv_buf_t* rbuf, const char* channel, void* u) { onUpload(rbuf, channel, u); }, this);
  if (sub == nullptr)
    return Status::failure(StatusCode::kUnavailable, "cannot subscribe to the map upload channel");
  if (lcm_subscription_set_queue_capacity(sub, queue_messages) != 0) {
    return Status::failure(StatusCode::kInvalidArgument, "cannot bound the map upload queue");
  }
  return Status::success();
}

int LcmLink::handle(int timeout_ms) {
  if (lcm_ == nullptr) return -1;
  return lcm_handle_timeout(lcm_, timeout_ms);
}

bool LcmLink::publishBytes(const std::string& channel, std::span<const std::uint8_t> bytes, Lane lane) {
  _lcm_t* const lcm = lane == Lane::kProcessing ? processing_lcm_ : lcm_;
  if (lcm == nullptr || bytes.empty() ||
      lcm_publish(lcm, channel.c_str(), bytes.data(), static_cast<unsigned int>(bytes.size())) != 0) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

}  // namespace fidpose::node
