// SPDX-License-Identifier: Apache-2.0
// Frames of a scenario: what is drawn (faces toward the camera only), the truth in the camera frame, the
// sub-exposures of motion blur, and the rendering's determinism by seed and realisation.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/so3.hpp"
#include "image/image_buffer.hpp"
#include "scenario/scenario_renderer.hpp"
#include "scenario/scene_file.hpp"
#include "scenario/scene_frames.hpp"
#include "support/alloc_counter.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

SceneSpec parseOk(const std::string& text) {
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  INFO(e.toString());
  REQUIRE(e.ok());
  return spec;
}

// A box with a grid on every face, turning about the camera's y axis, the camera 1.5 m away.
const char* kBox = R"(fidpose_scene: 1
name: box
seed: 4
camera:
  resolution: [800, 600]
  fx: 700
  frame_rate_hz: 10
  exposure_s: 0.04
  motion_samples: 3
  pose: {t_m: [0.1, 0, 0], rpy_deg: [0, 0, 5]}
  sensor: {blur_sigma_px: 0.6, read_noise_dn: 2, gain_e_per_dn: 5}
targets:
  - name: box
    kind: box
    size_m: [0.3, 0.3, 0.3]
    faces:
      - {face: +x, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 0}}
      - {face: -x, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 1}}
      - {face: +y, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 2}}
      - {face: -y, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 3}}
      - {face: +z, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 4}}
      - {face: -z, grid: {rows: 1, cols: 1, side_m: 0.12, first_id: 5}}
    trajectory:
      kind: rotation_slide
      start: {t_m: [0.1, 0, 1.5], rpy_deg: [0, 0, 0]}
      axis: [0, 1, 0]
      pivot_m: [0.1, 0, 1.5]
      rate_deg_s: 90
      slide: [1, 0, 0]
      speed_m_s: 0.1
      frames: 10
)";

// Two targets that pass each other in depth, so the drawing order changes during the scene: a box coming
// closer and a board moving away, both seen with motion blur of five sub-exposures.
const char* kCrossing = R"(fidpose_scene: 1
name: crossing
seed: 9
camera:
  resolution: [640, 480]
  fx: 600
  frame_rate_hz: 10
  exposure_s: 0.03
  motion_samples: 5
targets:
  - name: box
    kind: box
    size_m: [0.2, 0.2, 0.2]
    faces:
      - {face: -z, grid: {rows: 2, cols: 2, side_m: 0.06, first_id: 0}}
      - {face: +x, grid: {rows: 1, cols: 1, side_m: 0.1, first_id: 4}}
    trajectory:
      kind: rotation_slide
      start: {t_m: [-0.3, 0, 2.5], rpy_deg: [0, 20, 0]}
      axis: [0, 1, 0]
      pivot_m: [-0.3, 0, 2.5]
      rate_deg_s: 30
      slide: [0, 0, -1]
      speed_m_s: 1.5
      frames: 12
  - name: board
    kind: board
    grid: {rows: 2, cols: 3, side_m: 0.05, gap_m: 0.01, first_id: 10}
    trajectory:
      kind: rotation_slide
      start: {t_m: [0.3, 0, 1.2], rpy_deg: [180, 0, 0]}
      axis: [1, 0, 0]
      pivot_m: [0.3, 0, 1.2]
      rate_deg_s: 10
      slide: [0, 0, 1]
      speed_m_s: 1.0
      frames: 12
)";

bool sameScene(const Scene& a, const Scene& b) {
  if (a.markers.size() != b.markers.size() || a.polygons.size() != b.polygons.size() ||
      a.polygon_vertices != b.polygon_vertices)
    return false;
  for (std::size_t i = 0; i < a.markers.size(); ++i) {
    const MarkerItem &x = a.markers[i], &y = b.markers[i];
    if (x.id != y.id || x.dictionary != y.dictionary || x.style != y.style || x.side_m != y.side_m ||
        x.T_C_M.matrix() != y.T_C_M.matrix())
      return false;
  }
  for (std::size_t i = 0; i < a.polygons.size(); ++i) {
    const PolygonItem &x = a.polygons[i], &y = b.polygons[i];
    if (x.first_vertex != y.first_vertex || x.vertex_count != y.vertex_count ||
        x.reflectance != y.reflectance || x.T_C_P.matrix() != y.T_C_P.matrix())
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("the frame builder draws buildFrame's scenes without allocating", "[scenario][alloc]") {
  const SceneSpec spec = parseOk(kCrossing);
  FrameBuilder builder;
  CHECK(builder.build(0).code == StatusCode::kInvalidArgument);  // before init
  REQUIRE(builder.init(spec).ok());
  CHECK(builder.build(-1).code == StatusCode::kInvalidArgument);
  CHECK(builder.build(spec.frames).code == StatusCode::kInvalidArgument);
  std::vector<Scene> scenes;
  FrameTruth truth;
  bool box_first = false, board_first = false;
  for (int frame = 0; frame < spec.frames; ++frame) {
    buildFrame(spec, frame, &scenes, &truth);
    std::uint64_t allocations = 0;
    {
      const test::AllocationScope scope;
      REQUIRE(builder.build(frame).ok());
      allocations = scope.count();
    }
    CHECK(allocations == 0);
    REQUIRE(builder.sceneCount() == 5);
    REQUIRE(scenes.size() == 5);
    for (int k = 0; k < 5; ++k) CHECK(sameScene(builder.scenes()[k], scenes[static_cast<std::size_t>(k)]));
    // The drawing order is farthest first: it flips once the box has come nearer than the board.
    REQUIRE(!truth.owners.empty());
    (truth.owners.front().target == 0 ? box_first : board_first) = true;
  }
  CHECK(box_first);
  CHECK(board_first);
}

TEST_CASE("a frame draws the faces toward the camera and its truth is in the camera frame", "[scenario]") {
  const SceneSpec spec = parseOk(kBox);
  std::vector<Scene> scenes;
  FrameTruth truth;
  for (int frame : {0, 3, 9}) {
    buildFrame(spec, frame, &scenes, &truth);
    REQUIRE(scenes.size() == 3);
    REQUIRE(truth.targets.size() == 1);
    const TargetSpec& t = spec.targets[0];
    const Pose T_C_T = inversePose(spec.camera.T_B_C) * t.trajectory[static_cast<std::size_t>(frame)].T_B_T;
    CHECK((truth.targets[0].T_C_T.matrix() - T_C_T.matrix()).norm() < 1e-12);
    CHECK(truth.utime == t.trajectory[static_cast<std::size_t>(frame)].utime);
    // Exactly the markers whose face looks at the camera are drawn, at most three of a box.
    int facing = 0;
    for (std::size_t i = 0; i < t.markers.size(); ++i) {
      const Pose T_C_M = T_C_T * t.T_T_M_actual[i];
      facing += T_C_M.linear().col(2).dot(T_C_M.translation()) < 0 ? 1 : 0;
    }
    CHECK(static_cast<int>(truth.owners.size()) == facing);
    CHECK(facing >= 1);
    CHECK(facing <= 3);
    for (const Scene& s : scenes) CHECK(static_cast<int>(s.markers.size()) == facing);
    // The middle sub-exposure is the frame time; the others are spread over the exposure.
    const Scene& mid = scenes[1];
    for (std::size_t k = 0; k < mid.markers.size(); ++k) {
      const MarkerOwner& o = truth.owners[k];
      const Pose expected = T_C_T * t.T_T_M_actual[static_cast<std::size_t>(o.marker)];
      CHECK((mid.markers[k].T_C_M.matrix() - expected.matrix()).norm() < 1e-12);
      // The first sub-exposure is a third of the exposure earlier: turned back by 90 deg/s * 0.04 s / 3.
      const Eigen::Matrix3d dR =
          scenes[0].markers[k].T_C_M.linear() * mid.markers[k].T_C_M.linear().transpose();
      CHECK(logSO3(dR).norm() == Approx(0.5 * M_PI * 0.04 / 3).epsilon(1e-9));
    }
    // The velocities in C: the rotation about the camera's y (the bench axis rotated by T_C_B).
    CHECK((truth.targets[0].w_C - spec.camera.T_B_C.linear().transpose() * Eigen::Vector3d(0, 0.5 * M_PI, 0))
              .norm() < 1e-12);
  }
}

TEST_CASE("frames render deterministically by seed and realisation", "[scenario]") {
  const SceneSpec spec = parseOk(kBox);
  ScenarioRenderer r;
  REQUIRE(r.init(spec).ok());
  ImageBuffer a(800, 600), b(800, 600), c(800, 600);
  REQUIRE(r.renderFrame(2).ok());
  REQUIRE(r.exposeFrame(0, a.mut()).ok());
  REQUIRE(r.exposeFrame(1, c.mut()).ok());
  // Another renderer, frames in another order: the same bytes for the same frame and realisation.
  ScenarioRenderer r2;
  REQUIRE(r2.init(spec).ok());
  REQUIRE(r2.renderFrame(7).ok());
  REQUIRE(r2.renderFrame(2).ok());
  REQUIRE(r2.exposeFrame(0, b.mut()).ok());
  int differ_same = 0, differ_other = 0;
  for (int y = 0; y < 600; ++y) {
    for (int x = 0; x < 800; ++x) {
      differ_same += a.view().row(y)[x] != b.view().row(y)[x] ? 1 : 0;
      differ_other += a.view().row(y)[x] != c.view().row(y)[x] ? 1 : 0;
    }
  }
  CHECK(differ_same == 0);
  CHECK(differ_other > 100000);  // another noise realisation changes most pixels
  // The marker truth is of the frame-time sub-exposure.
  REQUIRE(r.markerTruth().size() == r.truth().owners.size());
  CHECK(r.renderFrame(10).code == StatusCode::kInvalidArgument);
  CHECK(frameNoiseSeed(4, 2, 0) != frameNoiseSeed(4, 2, 1));
  CHECK(frameNoiseSeed(4, 2, 1) != frameNoiseSeed(4, 3, 1));
}
