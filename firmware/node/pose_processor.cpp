// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/pose_processor.hpp"

#include <algorithm>

#include "core/time_arith.hpp"
#include "firmware/node/messages.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::node {

Status PoseProcessor::init(const PoseProcessorConfig& config, Detector* detector, Tracker* tracker,
                           MarkerMap* map, std::int32_t map_version, PendingMapHook pending, LcmLink* link,
                           NodeStats* stats, int image_width, int image_height) {
  if (detector == nullptr || tracker == nullptr || map == nullptr || link == nullptr || stats == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "pose processor needs detector, tracker, map, link, stats");
  }
  if (config.max_markers < 1 || config.thumbnail_scale < 1) {
    return Status::failure(StatusCode::kInvalidArgument, "pose processor: bad capacities");
  }
  config_ = config;
  detector_ = detector;
  tracker_ = tracker;
  map_ = map;
  map_version_ = map_version;
  pending_ = pending;
  link_ = link;
  stats_ = stats;
  points_.clear();
  points_.reserve(static_cast<std::size_t>(4 * config.max_markers));
  const std::size_t thumb = static_cast<std::size_t>(image_width / config.thumbnail_scale) *
                            static_cast<std::size_t>(image_height / config.thumbnail_scale);
  thumbnail_.data.reserve(std::max<std::size_t>(thumb, 1));
  stats_->map_version = map_version_;
  stats_->map_markers = static_cast<std::int32_t>(map_->size());
  return Status::success();
}

void PoseProcessor::computeInfluence(const TrackOutput& out, const MarkerDetection* detections, int count) {
  // The points are the corners of this frame's markers found in the map, placed with the pose; each carries
  // its velocity from the tracker's motion (rotation about the target origin and translation).
  points_.clear();
  const Eigen::Vector3d v_C = out.velocity_C.head<3>();
  const Eigen::Vector3d omega_C = out.velocity_C.tail<3>();
  const Eigen::Vector3d centre_C = out.T_C_T.translation();
  for (int i = 0; i < count; ++i) {
    const MarkerDetection& d = detections[i];
    const int m = map_->find(d.kind, d.dictionary, d.id);
    if (m < 0 || points_.size() + 4 > points_.capacity()) continue;
    const std::size_t first = points_.size();
    appendMarkerCorners(out.T_C_T * map_->poseT(static_cast<std::size_t>(m)),
                        map_->marker(static_cast<std::size_t>(m)).side_m, &points_);
    for (std::size_t k = first; k < points_.size(); ++k) {
      points_[k].v_rotation_C = tangentialVelocity(omega_C, centre_C, points_[k].p_C);
      points_[k].v_translation_C = v_C;
    }
  }
  influence_ = influencingParameters(points_);
}

void PoseProcessor::track(std::int64_t t_us, const MarkerDetection* markers, int count, bool full_frame,
                          TrackOutput* out) {
  Status tracked = tracker_->update(t_us, markers, count, full_frame, out);
  if (tracked.code == StatusCode::kRefused) {
    // Not after the newest frame tracked (a source looping back, a stepped clock, repeated stamps):
    // refusing would hold every frame off until time caught up; starting over from this frame's own
    // estimate gives a pose at once.
    tracker_->reset();
    stats_->tracker_resets.fetch_add(1, std::memory_order_relaxed);
    tracked = tracker_->update(t_us, markers, count, full_frame, out);
  }
  if (!tracked.ok()) {
    *out = TrackOutput{};  // LOST
    out->t_us = t_us;
  }
}

void PoseProcessor::process(const platform::CapturedFrame& frame, const FrameTimes& times) {
  if (pending_.take != nullptr) {
    std::int32_t version = 0;
    if (pending_.take(pending_.user, map_, &version)) {
      tracker_->setMap(*map_);
      map_version_ = version;
      stats_->map_version = version;
      stats_->map_markers = static_cast<std::int32_t>(map_->size());
    }
  }
  bool restamped = false;
  const std::int64_t t_us = frameTimeUs(frame, config_.timestamps, &restamped);
  if (restamped) stats_->frames_restamped.fetch_add(1, std::memory_order_relaxed);
  PixelRect roi;
  const bool use_roi = tracker_->predictRoi(t_us, &roi);
  const Status detected = use_roi ? detector_->detect(frame.image, roi) : detector_->detect(frame.image);
  const MarkerDetection* markers = detector_->markers().data();
  const int count = detected.ok() ? static_cast<int>(detector_->markers().size()) : 0;
  const DetectorStats& ds = detector_->stats();
  std::uint64_t overflows = static_cast<std::uint64_t>(ds.candidates_dropped + ds.markers_dropped);

  int matched = 0;
  for (int i = 0; i < count; ++i)
    matched += map_->find(markers[i].kind, markers[i].dictionary, markers[i].id) >= 0;

  const std::uint64_t dropped_before = tracker_->markersDropped();
  TrackOutput out;
  track(t_us, markers, count, !use_roi, &out);
  overflows += tracker_->markersDropped() - dropped_before;

  PoseFrameInfo info;
  info.utime = t_us;
  info.frame_seq = static_cast<std::int64_t>(frame.sequence);
  info.status = poseStatusOf(out.status, map_->size(), matched, was_lost_);
  info.map_version = map_version_;
  info.tone_gamma = detector_->params().tone_gamma;
  was_lost_ = out.status == TrackStatus::kLost;
  if (out.status == TrackStatus::kOk) {
    computeInfluence(out, markers, count);
  } else {
    influence_.reset();
  }
  const std::int64_t now_ns = platform::monotonicNs();
  info.latency_us = static_cast<std::int32_t>(
      std::clamp<std::int64_t>(saturatingSub(now_ns, frame.t_ready_ns) / 1000, 0, INT32_MAX));
  info.cpu_us = static_cast<std::int32_t>(
      std::clamp<std::int64_t>((threadCpuNs() - times.cpu_start_ns) / 1000, 0, INT32_MAX));
  fillPose(out, info, influence_, &pose_);
  link_->publish(pose_, &link_->pose_encoder, link_->channels().pose, LcmLink::Lane::kProcessing);
  if (out.status == TrackStatus::kOk) stats_->poses_ok.fetch_add(1, std::memory_order_relaxed);

  if (config_.publish_detections) {
    const int left_out = fillDetections(markers, count, t_us, info.frame_seq, &detections_);
    stats_->markers_dropped.fetch_add(static_cast<std::uint64_t>(left_out), std::memory_order_relaxed);
    link_->publish(detections_, &link_->detections_encoder, link_->channels().detections,
                   LcmLink::Lane::kProcessing);
  }
  // Timed on the monotonic hand-out clock: a sim source's capture stamps follow its scene.
  const std::int64_t ready_us = frame.t_ready_ns / 1000;
  if (config_.thumbnail_period_s > 0.0 && ready_us >= next_thumbnail_us_) {
    next_thumbnail_us_ = saturatingAdd(ready_us, static_cast<std::int64_t>(config_.thumbnail_period_s * 1e6));
    if (fillThumbnail(frame.image, config_.thumbnail_scale, t_us, info.frame_seq, &thumbnail_)) {
      link_->publish(thumbnail_, &link_->image_encoder, link_->channels().image, LcmLink::Lane::kProcessing);
    }
  }
  if (overflows > 0) stats_->capacity_overflows.fetch_add(overflows, std::memory_order_relaxed);
}

}  // namespace fidpose::node
