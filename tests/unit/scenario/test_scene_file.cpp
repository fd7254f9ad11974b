// SPDX-License-Identifier: Apache-2.0
// Scene files: the shipped examples read into the targets and trajectories they describe; every kind of
// bad input is refused with its line and key path, leaving the caller's scene untouched.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/so3.hpp"
#include "minimal_scene.hpp"
#include "scenario/scene_file.hpp"
#include "support/test_paths.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

std::string readScene(const std::string& name) {
  std::ifstream in((fidpose::test::sourceDir() / "tools/sim/scenes").string() + "/" + name);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SceneSpec parseOk(const std::string& text) {
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  INFO(e.toString());
  REQUIRE(e.ok());
  return spec;
}

const char* const kMinimal = fidpose::test::kMinimalScene;

// The minimal scene with `from` replaced by `to` (once; it must occur).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the shipped example scenes read into their targets and trajectories", "[scenario]") {
  SECTION("the satellite mock-up on the rotation stage, with calibration and placement errors") {
    const SceneSpec s = parseOk(readScene("mockup_errors.yaml"));
    REQUIRE(s.targets.size() == 1);
    const TargetSpec& t = s.targets[0];
    CHECK(t.kind == TargetKind::kBox);
    CHECK(t.markers.size() == 6 + 4 + 4);
    CHECK(t.plates.size() == 6);  // three faces with grids, three plain ones
    CHECK(s.frames == 60);
    CHECK(s.camera.motion_samples == 3);
    CHECK(s.camera.supersample == 4);
    CHECK(s.camera.sensor.gain_e_per_dn == 6.0);
    CHECK(s.camera.pipeline_camera.fx == Approx(1100 * 1.0005));
    CHECK(s.camera.pipeline_camera.cx == Approx(639.5 + 0.3));
    // The markers of the +z face lie on it and face out of it.
    for (std::size_t i = 0; i < 6; ++i) {
      CHECK(t.markers[i].t_T_M.z() == Approx(0.15));
      CHECK((t.markers[i].T_T_M().linear().col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
    }
    // Placement error: the actual poses differ from the map's, by about the scene's sigmas.
    double worst = 0.0;
    for (std::size_t i = 0; i < t.markers.size(); ++i) {
      const double d = (t.T_T_M_actual[i].translation() - t.markers[i].t_T_M).norm();
      CHECK(d > 0.0);
      worst = std::max(worst, d);
    }
    CHECK(worst < 6 * 0.0002 * std::sqrt(3.0));
    // The rotation stage turns 10 deg/s for 60 frames at 10 Hz.
    const double turned =
        logSO3(t.trajectory.back().T_B_T.linear() * t.trajectory.front().T_B_T.linear().transpose()).norm();
    CHECK(turned == Approx(59 * 0.1 * 10 * M_PI / 180));
  }
  SECTION("the Stewart platform's 13 poses in three runs") {
    const SceneSpec s = parseOk(readScene("stewart_platform.yaml"));
    const TargetSpec& t = s.targets[0];
    CHECK(t.kind == TargetKind::kStewartTop);
    CHECK(t.markers.size() == 3);
    CHECK(s.frames == 13 * 5 * 3);
    CHECK(t.trajectory[5 * 13].run == 1);
    CHECK(t.trajectory[5 * 13 + 5 * 7].pose_index == 7);
    // Pose 3 (index 2) is 1175 mm above the base, which sits at the bench origin.
    CHECK(t.trajectory[10].T_B_T.translation().z() == Approx(1.175));
    CHECK(s.camera.T_B_C.translation().z() == Approx(2.0));
  }
  SECTION("the dot board on the ISO 9283 poses") {
    const SceneSpec s = parseOk(readScene("iso9283_dots.yaml"));
    const TargetSpec& t = s.targets[0];
    CHECK(t.markers.size() == 9);
    CHECK(t.markers[0].kind == MarkerKind::kDots);
    CHECK(t.markers[8].id == 9);
    CHECK(s.frames == 5 * 6 * 3);
    // P1 is the cube's centre.
    CHECK((t.trajectory[0].T_B_T.translation() - Eigen::Vector3d(0, 0, 1.2)).norm() < 1e-12);
  }
  SECTION("the mock-up without errors: the pipeline's camera and map are the true ones") {
    const SceneSpec s = parseOk(readScene("mockup_rotation.yaml"));
    const TargetSpec& t = s.targets[0];
    CHECK(s.camera.pipeline_camera.fx == s.camera.camera.fx);
    CHECK(s.camera.pipeline_camera.cx == s.camera.camera.cx);
    for (std::size_t i = 0; i < t.markers.size(); ++i) {
      CHECK((t.T_T_M_actual[i].matrix() - t.markers[i].T_T_M().matrix()).norm() == 0.0);
    }
  }
  SECTION("the board and the single markers") {
    const SceneSpec b = parseOk(readScene("board_poses.yaml"));
    CHECK(b.targets[0].markers.size() == 12);
    CHECK(b.frames == 16);
    const SceneSpec m = parseOk(readScene("single_markers.yaml"));
    CHECK(m.targets[0].markers.size() == 2);
    CHECK(m.targets[0].markers[1].dictionary == DictionaryId::DICT_APRILTAG_36h11);
    CHECK(m.targets[0].marker_quiet_zone_cells == 1.0);
  }
}

TEST_CASE("bad scene files are refused with the line and key at fault", "[scenario]") {
  struct Case {
    std::string text;
    std::string expected;  // part of the message
    int line;              // 0: not checked
  };
  const Case cases[] = {
      {"name: x\n", "starts with 'fidpose_scene: 1'", 0},
      {edited("fidpose_scene: 1", "fidpose_scene: 2"), "unsupported format version 2", 1},
      {edited("  fx: 500", "  fx: -500"), "camera.fx: must be a number in [1, 1000000], not '-500'", 5},
      {edited("  fx: 500", "  fx: five"), "camera.fx: must be a number in [1, 1000000], not 'five'", 5},
      {edited("  fx: 500", "  fx: 500\n  focal: 3"), "camera.focal: unknown key", 6},
      {edited("  fx: 500", "  fx: 500\n  motion_samples: 4"), "must be odd", 6},
      {edited("  fx: 500", "  fx: 500\n  exposure_s: 0.5"), "longer than a frame period", 6},
      {edited("side_m: 0.05", "side_m: -0.05"), "targets[0].grid.side_m", 9},
      {edited("side_m: 0.05", "side_m: 0.05, dictionary: DICT_7X7_9"), "unknown dictionary 'DICT_7X7_9'", 9},
      {edited("side_m: 0.05", "side_m: 0.05, first_id: 249"), "DICT_6X6_250 id 250", 9},
      {edited("kind: board", "kind: cube"), "must be board, box, stewart_top or markers", 8},
      {edited("kind: board", "kind: board\n    faces: []"), "unknown key for a target of kind board", 9},
      {edited("kind: static", "kind: spiral"), "must be static, poses, rotation_slide", 10},
      {edited("frames: 2}", "frames: 2, rate_deg_s: 3}"), "unknown key for a trajectory of kind static", 10},
      {edited("rpy_deg: [180, 0, 0]", "rpy_deg: [180, 0]"), "rpy_deg: must hold 3 numbers, not 2", 10},
      {edited("  fx: 500", "\tfx: 500"), "cannot start any token", 5},  // a tab indenting a key
      {std::string(kMinimal).substr(0, std::string(kMinimal).find("targets:")) + "targets: []\n",
       "at least one target", 6},
      {std::string(kMinimal) +
           "  - name: board\n    kind: board\n    grid: {rows: 1, cols: 1, side_m: 0.05}\n"
           "    trajectory: {kind: static, pose: {}}\n",
       "target 'board' named twice", 0},
      {edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
              "kind: box\n    size_m: [0.1, 0.1, 0.1]\n    faces: [{face: +z, grid: {rows: 2, cols: 2, "
              "side_m: 0.05}}]"),
       "does not fit its face", 0},
      {edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
              "kind: box\n    size_m: [0.3, 0.3, 0.3]\n    faces: [{face: +w, grid: {rows: 1, cols: 1, "
              "side_m: 0.05}}]"),
       "must be one of +x, -x", 0},
      {edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
              "kind: board\n    grid: {rows: 2, cols: 5, side_m: 0.05, dots: true}"),
       "dot marker 10", 0},
      {edited("kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2",
              "kind: rotation_slide, start: {}, axis: [0, 0, 0], frames: 3"),
       "rotation axis is zero", 10},
  };
  for (const Case& c : cases) {
    SceneSpec spec;
    spec.name = "untouched";
    const ParseError e = parseSceneFile(c.text, &spec);
    INFO(c.text);
    INFO(e.toString());
    CHECK_FALSE(e.ok());
    CHECK(e.toString().find(c.expected) != std::string::npos);
    if (c.line > 0) CHECK(e.line == c.line);
    CHECK(spec.name == "untouched");
  }
}

TEST_CASE("placement errors are drawn from the seed with the scene's sigmas", "[scenario]") {
  const std::string text =
      edited("grid: {rows: 2, cols: 2, side_m: 0.05}",
             "grid: {rows: 20, cols: 20, side_m: 0.01, gap_m: 0.002, dictionary: DICT_6X6_1000}\n"
             "    placement_error: {sigma_m: 0.001, sigma_deg: 0.5}");
  const SceneSpec a = parseOk(text);
  const SceneSpec b = parseOk(text);
  const SceneSpec c = parseOk(edited("name: minimal", "name: minimal\nseed: 99") + "");
  const TargetSpec& t = a.targets[0];
  REQUIRE(t.markers.size() == 400);
  double sum2_t = 0.0, sum2_r = 0.0;
  for (std::size_t i = 0; i < t.markers.size(); ++i) {
    // The same file gives the same errors.
    CHECK((t.T_T_M_actual[i].matrix() - b.targets[0].T_T_M_actual[i].matrix()).norm() == 0.0);
    const Pose d = inversePose(t.markers[i].T_T_M()) * t.T_T_M_actual[i];
    sum2_t += d.translation().squaredNorm();
    sum2_r += logSO3(d.linear()).squaredNorm();
  }
  // 1200 samples per quantity: the sample sigma's relative sd is 1 / sqrt(2400) = 2 %; 8 % is 4 sd.
  CHECK(std::sqrt(sum2_t / (3 * 400)) == Approx(0.001).epsilon(0.08));
  CHECK(std::sqrt(sum2_r / (3 * 400)) == Approx(0.5 * M_PI / 180).epsilon(0.08));
  // Without a placement error the actual poses are the nominal ones.
  for (std::size_t i = 0; i < c.targets[0].markers.size(); ++i) {
    CHECK((c.targets[0].T_T_M_actual[i].matrix() - c.targets[0].markers[i].T_T_M().matrix()).norm() == 0.0);
  }
}

TEST_CASE("a key with nothing after it is an absent optional section, a refused required one", "[scenario]") {
  SECTION("an empty optional section keeps its defaults") {
    const SceneSpec s = parseOk(edited("  fx: 500", "  fx: 500\n  sensor:\n  pose:"));
    CHECK(s.camera.sensor.white_level == SensorParams{}.white_level);
    CHECK(s.camera.T_B_C.matrix() == Pose::Identity().matrix());
  }
  struct Case {
    std::string text;
    std::string expected;
    int line;
  };
  const Case cases[] = {
      {edited("camera:\n  resolution: [640, 480]\n  fx: 500", "camera:"),
       "camera: must be a mapping of keys, not nothing", 3},
      {edited("{kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2}",
              "{kind: poses, poses: [{t_m: [0, 0, 1]}, ]}"),
       "", 10},
      {edited("{kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2}",
              "\n      kind: poses\n      poses:\n        - {t_m: [0, 0, 1]}\n        -\n"),
       "targets[0].trajectory.poses[1]: must be a mapping of keys, not nothing", 0},
  };
  for (const Case& c : cases) {
    SceneSpec spec;
    spec.name = "untouched";
    const ParseError e = parseSceneFile(c.text, &spec);
    INFO(c.text);
    INFO(e.toString());
    if (c.expected.empty()) {
      CHECK(e.ok());  // a trailing comma in a flow sequence adds no item
      continue;
    }
    CHECK_FALSE(e.ok());
    CHECK(e.toString().find(c.expected) != std::string::npos);
    if (c.line > 0) CHECK(e.line == c.line);
    CHECK(spec.name == "untouched");
  }
}

TEST_CASE("a Stewart top's ids are whole numbers", "[scenario]") {
  const std::string top = "kind: stewart_top\n    plate_radius_m: 0.3\n    side_m: 0.1\n    ids: [1, 2, 3]";
  const std::string from = "kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}";
  CHECK(parseOk(edited(from, top)).targets[0].markers[2].id == 3);
  for (const char* ids : {"[1, 2.5, 3]", "[1, 2, 1e300]", "[-1, 2, 3]"}) {
    std::string text = top;
    text.replace(text.find("[1, 2, 3]"), 9, ids);
    SceneSpec spec;
    const ParseError e = parseSceneFile(edited(from, text), &spec);
    INFO(ids);
    CHECK(std::string(e.message).find("targets[0].ids: must be three whole numbers") == 0);
  }
}
