// SPDX-License-Identifier: Apache-2.0
// The tracker on rendered frames through the detector: the satellite mock-up on the rotation stage and
// slide (tools/sim/scenes/mockup_rotation.yaml), the window against frame by frame on the same detections.
#include <catch2/catch.hpp>

#include <string>

#include "detect/detector.hpp"
#include "image/image_buffer.hpp"
#include "scenario/scenario_renderer.hpp"
#include "scenario/scene_file.hpp"
#include "support/render_fixture.hpp"
#include "track_stats.hpp"

using namespace fidpose;
using namespace fidpose::test;

TEST_CASE("on rendered frames of the mock-up the window is at least as accurate as frame by frame",
          "[track][rendered]") {
  const std::string text = shippedSceneText("mockup_rotation.yaml");
  REQUIRE(!text.empty());
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  INFO(e.toString());
  REQUIRE(e.ok());
  REQUIRE(spec.targets.size() == 1);

  MarkerMap map;
  REQUIRE(map.init(64).ok());
  for (const MapMarker& m : spec.targets[0].markers) REQUIRE(map.add(m).ok());
  const CameraModel camera = spec.camera.pipeline_camera.toCameraModel();
  Detector detector;
  DetectorParams params;
  params.dictionary_count = 1;
  params.dictionaries[0] = DictionaryId::DICT_6X6_250;
  REQUIRE(detector.init(DetectorLimits{}, params).ok());
  REQUIRE(detector.setCamera(camera).ok());
  ScenarioRenderer renderer;
  REQUIRE(renderer.init(spec).ok());
  ImageBuffer image(camera.width(), camera.height());

  TrackerConfig config;
  config.accel_psd = 1e-3;
  config.angular_accel_psd = 1e-3;
  Tracker tracker;
  REQUIRE(tracker.init(config, camera, map).ok());
  TargetPoseEstimator single;
  REQUIRE(single.init(64).ok());
  ErrorStats windowed, frame_by_frame;
  int not_ok = 0, rois = 0, roi_misses = 0;
  for (int f = 0; f < spec.frames; ++f) {
    REQUIRE(renderer.renderFrame(f).ok());
    REQUIRE(renderer.exposeFrame(1, image.mut()).ok());
    const Pose truth = renderer.truth().targets[0].T_C_T;
    const std::int64_t t_us = renderer.truth().utime;
    // The whole frame is searched (region-of-interest detection is the node's business); the predicted
    // region must still hold every detected corner.
    PixelRect roi;
    const bool use_roi = tracker.predictRoi(t_us, &roi);
    REQUIRE(detector.detect(image.view()).ok());
    const FixedVector<MarkerDetection>& dets = detector.markers();
    rois += use_roi ? 1 : 0;
    for (std::size_t i = 0; use_roi && i < dets.size(); ++i) {
      for (const Point2& c : dets[i].corners) {
        roi_misses += c.x < roi.x0 || c.y < roi.y0 || c.x >= roi.x0 + roi.width || c.y >= roi.y0 + roi.height;
      }
    }
    TrackOutput out;
    REQUIRE(tracker.update(t_us, dets.data(), static_cast<int>(dets.size()), true, &out).ok());
    TargetPose sp;
    if (out.status != TrackStatus::kOk ||
        !single.estimate(camera, map, dets.data(), static_cast<int>(dets.size()), &sp).ok()) {
      ++not_ok;
      continue;
    }
    windowed.add(truth, out.T_C_T, out.cov);
    frame_by_frame.add(truth, sp.refined.T_C_T, sp.refined.cov);
  }
  CAPTURE(not_ok, rois, roi_misses, windowed.positionRms(), frame_by_frame.positionRms(),
          windowed.rotationRms(), frame_by_frame.rotationRms(), windowed.meanNees(),
          frame_by_frame.meanNees());
  CHECK(not_ok <= 1);
  CHECK(roi_misses == 0);
  CHECK(windowed.positionRms() <= frame_by_frame.positionRms());
  CHECK(windowed.rotationRms() <= frame_by_frame.rotationRms());
  // The detector's corner covariances make the single-frame NEES what it is; the window adds no
  // over-confidence of its own.
  CHECK(windowed.meanNees() <= 1.1 * frame_by_frame.meanNees());
}
