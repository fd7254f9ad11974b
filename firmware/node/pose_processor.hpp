// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "camera/camera_model.hpp"
#include "detect/detector.hpp"
#include "fidpose/detections_t.hpp"
#include "fidpose/image_t.hpp"
#include "fidpose/pose_t.hpp"
#include "firmware/node/frame_time.hpp"
#include "firmware/node/lcm_link.hpp"
#include "firmware/node/node_stats.hpp"
#include "firmware/node/pipeline.hpp"
#include "map/marker_map.hpp"
#include "metrology/influencing_params.hpp"
#include "track/tracker.hpp"

namespace fidpose::node {

/// Where an accepted map upload waits for the frame boundary: `take` swaps it into `active` and sets
/// `version` when one waits (true then); it never blocks or allocates. Null `take`: no uploads.
struct PendingMapHook {
  bool (*take)(void* user, MarkerMap* active, std::int32_t* version) = nullptr;
  void* user = nullptr;
};

/// What the pose processor publishes and how often.
struct PoseProcessorConfig {
  bool publish_detections = true;
  double thumbnail_period_s = 0.0;  ///< 0: no thumbnails
  int thumbnail_scale = 4;
  int max_markers = 64;        ///< detector's markers per frame (sizes the influencing points)
  TimestampWindow timestamps;  ///< where capture stamps are believed (outside: the receive time)
};

/// The frame path of the node: take a pending map at the frame boundary, check the frame's capture stamp
/// against the window (outside it the receive time is used, counted), search the tracker's predicted
/// region (or the whole frame), update the tracker (a frame not after the newest one tracked resets the
/// tracker, counted, and is taken), compute the influencing parameters, encode and publish pose_t (and
/// detections_t, and now and then a thumbnail). Everything it borrows is sized before
/// init(); process() allocates nothing.
class PoseProcessor : public FrameProcessor {
 public:
  /// Borrows every part (they must outlive the processor). `map` is the map the tracker was given;
  /// `pending` gives the uploads (the map manager's takePending). Sizes the message buffers and the
  /// influencing points.
  Status init(const PoseProcessorConfig& config, Detector* detector, Tracker* tracker, MarkerMap* map,
              std::int32_t map_version, PendingMapHook pending, LcmLink* link, NodeStats* stats,
              int image_width, int image_height);

  void process(const platform::CapturedFrame& frame, const FrameTimes& times) override;

  /// The last pose message published (for tests and the exit summary; read after the pipeline stopped).
  [[nodiscard]] const pose_t& lastPose() const { return pose_; }

 private:
  void computeInfluence(const TrackOutput& out, const MarkerDetection* detections, int count);
  void track(std::int64_t t_us, const MarkerDetection* markers, int count, bool full_frame, TrackOutput* out);

  PoseProcessorConfig config_;
  Detector* detector_ = nullptr;
  Tracker* tracker_ = nullptr;
  MarkerMap* map_ = nullptr;
  PendingMapHook pending_;
  LcmLink* link_ = nullptr;
  NodeStats* stats_ = nullptr;
  std::int32_t map_version_ = 0;
  bool was_lost_ = true;
  std::int64_t next_thumbnail_us_ = 0;
  pose_t pose_{};
  detections_t detections_{};
  image_t thumbnail_{};
  std::vector<InfluencePoint> points_;  // reserved at init, reused every frame
  std::optional<InfluencingParams> influence_;
};

}  // namespace fidpose::node
