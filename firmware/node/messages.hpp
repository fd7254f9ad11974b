// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>

#include "detect/detection.hpp"
#include "fidpose/detections_t.hpp"
#include "fidpose/health_t.hpp"
#include "fidpose/image_t.hpp"
#include "fidpose/pose_t.hpp"
#include "image/image_view.hpp"
#include "metrology/influencing_params.hpp"
#include "platform/capture/frame_source.hpp"
#include "track/tracker.hpp"

namespace fidpose::node {

/// Per-frame facts of the node that go into pose_t besides the tracker's output.
struct PoseFrameInfo {
  std::int64_t utime = 0;                    ///< capture time, microseconds (CLOCK_MONOTONIC)
  std::int64_t frame_seq = 0;                ///< the source's sequence number
  std::int8_t status = pose_t::STATUS_LOST;  ///< one of pose_t::STATUS_*
  std::int32_t map_version = 0;
  std::int32_t latency_us = 0;  ///< frame ready to encoding
  std::int32_t cpu_us = 0;      ///< processing thread CPU time of this frame
  double tone_gamma = 1.0;      ///< the tone curve the detector was told (DetectorParams::tone_gamma)
};

/// The pose_t status of a tracker result. `map_markers` is the map's size, `matched` the detections of
/// this frame found in the map, `was_lost` whether the previous frame was already lost.
std::int8_t poseStatusOf(TrackStatus status, std::size_t map_markers, int matched, bool was_lost);

/// Fills `msg` from the tracker's output (pose, covariance in DESIGN.md's convention, counts, timing) and
/// the influencing parameters (absent: NaN). Fields without meaning for the status are NaN (counts 0), as
/// pose_t.lcm says. Allocation-free.
void fillPose(const TrackOutput& out, const PoseFrameInfo& info,
              const std::optional<InfluencingParams>& params, pose_t* msg);

/// Fills `msg` with up to detections_t::MAX_MARKERS of `count` detections; the rest are counted in
/// num_dropped, which is returned. Allocation-free.
int fillDetections(const MarkerDetection* detections, int count, std::int64_t utime, std::int64_t frame_seq,
                   detections_t* msg);

/// Downscales `image` by the integer factor `scale` (box mean) into `msg`, whose data vector must have
/// been reserved for the result at init (false, `msg` untouched, when it would not fit). Allocation-free.
bool fillThumbnail(const ImageView& image, int scale, std::int64_t utime, std::int64_t frame_seq,
                   image_t* msg);

/// The health_t capture state of a source state, given whether frames arrived in the last window.
std::int8_t healthCaptureState(platform::CaptureState state, bool frames_in_window);

}  // namespace fidpose::node
