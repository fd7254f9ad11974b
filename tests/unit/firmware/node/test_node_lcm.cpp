// SPDX-License-Identifier: Apache-2.0
// The node's publishing end to end in a private network namespace: frames from a test source go through
// the pipeline to a processor that fills pose_t, detections_t and thumbnails and publishes them with the
// LCM link; a receiver decodes every message. With publishing, the frame path still allocates nothing.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include <lcm/lcm.h>

#include "firmware/node/lcm_link.hpp"
#include "firmware/node/messages.hpp"
#include "firmware/node/pipeline.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "support/alloc_counter.hpp"
#include "support/private_network.hpp"
#include "test_frame_source.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

// Publishes what the pose processor publishes, from a made-up track: the pose moves with the frame number.
class PublishingProcessor : public FrameProcessor {
 public:
  explicit PublishingProcessor(LcmLink* link) : link_(link) {
    thumbnail_.data.reserve(160 * 120);
    for (int i = 0; i < 3; ++i) {
      detections_[i].id = 10 + i;
      detections_[i].dictionary = DictionaryId::DICT_6X6_250;
      detections_[i].corners[0] = {100.0 + i, 50.0};
      detections_[i].margin = 0.75;
    }
  }
  void process(const platform::CapturedFrame& frame, const FrameTimes& /*times*/) override {
    TrackOutput out;
    out.status = TrackStatus::kOk;
    out.T_C_T.translation() =
        Eigen::Vector3d(0.0, 0.0, 1.0 + 0.001 * static_cast<double>(frame.sequence % 100));
    out.cov = PoseCovariance::Identity() * 1e-6;
    out.markers_used = 3;
    out.points_used = 12;
    PoseFrameInfo info;
    info.utime = frame.t_capture_us;
    info.frame_seq = static_cast<std::int64_t>(frame.sequence);
    info.status = pose_t::STATUS_OK;
    info.map_version = 2;
    fillPose(out, info, std::nullopt, &pose_);
    link_->publish(pose_, &link_->pose_encoder, link_->channels().pose, LcmLink::Lane::kProcessing);
    fillDetections(detections_, 3, info.utime, info.frame_seq, &dets_);
    link_->publish(dets_, &link_->detections_encoder, link_->channels().detections,
                   LcmLink::Lane::kProcessing);
    // Every 50th frame processed (not by sequence: the ring may drop a frame when processing falls behind).
    if (processed_++ % 50 == 0 && fillThumbnail(frame.image, 2, info.utime, info.frame_seq, &thumbnail_)) {
      link_->publish(thumbnail_, &link_->image_encoder, link_->channels().image, LcmLink::Lane::kProcessing);
    }
  }

 private:
  LcmLink* link_;
  pose_t pose_{};
  detections_t dets_{};
  image_t thumbnail_{};
  MarkerDetection detections_[3];
  std::uint64_t processed_ = 0;
};

struct Received {
  std::atomic<int> poses{0}, detections{0}, images{0}, bad{0};
  std::atomic<std::int64_t> last_seq{-1};
};

void onPose(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  pose_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok() ||
      m.status != pose_t::STATUS_OK || m.q_C_T_wxyz[0] != 1.0 || m.markers_used != 3 || m.map_version != 2 ||
      m.cov_C_T[7] != 1e-6 || m.t_C_T_m[2] != 1.0 + 0.001 * static_cast<double>(m.frame_seq % 100)) {
    ++r->bad;
    return;
  }
  r->last_seq = m.frame_seq;
  ++r->poses;
}

void onDetections(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  detections_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 16, &m).ok() ||
      m.num_markers != 3 || m.markers[2].id != 12 || m.markers[1].corners_px[0][0] != 101.0f) {
    ++r->bad;
    return;
  }
  ++r->detections;
}

void onImage(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* r = static_cast<Received*>(user);
  image_t m{};
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  if (!platform::decodeChecked(std::span<const std::uint8_t>(p, rbuf->data_size), 1 << 20, &m).ok() ||
      m.width != 160 || m.height != 120 || m.scale != 2) {
    ++r->bad;
    return;
  }
  ++r->images;
}

void waitFinished(const Pipeline& pipeline) {
  for (int k = 0; k < 120'000 && !pipeline.finished(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace

TEST_CASE("published pose detections and thumbnails decode at the receiver", "[firmware_node][lcm]") {
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  platform::ChannelNames channels;
  REQUIRE(platform::makeChannelNames("TESTNODE", &channels).ok());
  LcmLink link;
  std::string error;
  REQUIRE(link.init(kUrl, channels, 160 * 120, &error).ok());
  // The processing thread's messages go out on an LCM instance no other thread touches.
  CHECK(link.lanesSeparate());

  lcm_t* rx = lcm_create(kUrl);
  REQUIRE(rx != nullptr);
  Received received;
  lcm_subscribe(rx, channels.pose.c_str(), onPose, &received);
  lcm_subscribe(rx, channels.detections.c_str(), onDetections, &received);
  lcm_subscribe(rx, channels.image.c_str(), onImage, &received);
  std::atomic<bool> stop_rx{false};
  std::thread rx_thread([&] {
    while (!stop_rx) lcm_handle_timeout(rx, 20);
  });

  test::TestFrameSource source(320, 240, 4, 500.0);  // paced, so the receiver keeps up
  PublishingProcessor processor(&link);
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.max_frames = 300;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  waitFinished(pipeline);
  pipeline.stop();
  for (int k = 0; k < 200 && received.poses < 300; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  stop_rx = true;
  rx_thread.join();
  lcm_destroy(rx);

  CHECK(link.publishFailures() == 0);
  CHECK(received.bad == 0);
  // Loopback multicast inside the namespace loses nothing at this rate.
  CHECK(received.poses == 300);
  CHECK(received.detections == 300);
  CHECK(received.images == 6);
  CHECK(received.last_seq >= 299);
}

TEST_CASE("a memq URL keeps both lanes on one instance, where a subscriber sees them",
          "[firmware_node][lcm]") {
  platform::ChannelNames channels;
  REQUIRE(platform::makeChannelNames("TESTMEMQ", &channels).ok());
  LcmLink link;
  std::string error;
  REQUIRE(link.init("memq://", channels, 16, &error).ok());
  CHECK_FALSE(link.lanesSeparate());
  pose_t pose{};
  CHECK(link.publish(pose, &link.pose_encoder, channels.pose, LcmLink::Lane::kProcessing));
  CHECK(link.publish(pose, &link.pose_encoder, channels.pose, LcmLink::Lane::kShared));
  CHECK(link.publishFailures() == 0);
}

TEST_CASE("publishing over LCM allocates nothing per frame over 10000 frames",
          "[firmware_node][lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  platform::ChannelNames channels;
  REQUIRE(platform::makeChannelNames("TESTALLOC", &channels).ok());
  LcmLink link;
  std::string error;
  REQUIRE(link.init(kUrl, channels, 160 * 120, &error).ok());
  test::TestFrameSource source(320, 240, 4, 0.0);
  PublishingProcessor processor(&link);
  NodeStats stats;
  Pipeline pipeline;
  // As the node does at start: the first publish of an LCM instance sets up its sender (allocates), so
  // each lane publishes once before the frames.
  health_t health{};
  REQUIRE(link.publish(health, &link.health_encoder, channels.health, LcmLink::Lane::kShared));
  REQUIRE(link.publish(health, &link.health_encoder, channels.health, LcmLink::Lane::kProcessing));
  PipelineConfig config;
  config.max_frames = 10'000;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  std::uint64_t counted = 0;
  {
    const test::AllocationScope scope;
    waitFinished(pipeline);
    counted = scope.count();
  }
  pipeline.stop();
  CHECK(pipeline.framesProcessed() == 10'000);
  CHECK(link.publishFailures() == 0);
  CHECK(counted == 0);
}
