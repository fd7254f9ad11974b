// SPDX-License-Identifier: Apache-2.0
// Scene files under hostile values: names that would leave an output folder, frames too large to render,
// too many markers, targets, samples or truth entries, and positions and sizes beyond a bench. Each is
// refused when the file is read, with its key path, line and column, before anything is rendered.
#include <catch2/catch.hpp>

#include <malloc.h>

#include <string>

#include "minimal_scene.hpp"
#include "scenario/scenario_renderer.hpp"
#include "scenario/scene_file.hpp"

using namespace fidpose;

namespace {

const char* const kMinimal = fidpose::test::kMinimalScene;

// The minimal scene with `from` replaced by `to` (once; it must occur).
std::string edited(const std::string& from, const std::string& to, std::string s = kMinimal) {
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

ParseError refused(const std::string& text) {
  SceneSpec spec;
  spec.name = "untouched";
  const ParseError e = parseSceneFile(text, &spec);
  INFO(text);
  REQUIRE_FALSE(e.ok());
  CHECK(spec.name == "untouched");
  return e;
}

SceneSpec accepted(const std::string& text) {
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  INFO(e.toString());
  REQUIRE(e.ok());
  return spec;
}

/// A board target of rows x cols markers of `dictionary`, `frames` static frames.
std::string boardTarget(const std::string& name, int rows, int cols, const std::string& dictionary,
                        int frames = 1) {
  return "  - name: " + name + "\n    kind: board\n    grid: {rows: " + std::to_string(rows) +
         ", cols: " + std::to_string(cols) + ", side_m: 0.01, gap_m: 0.002, dictionary: " + dictionary +
         "}\n    trajectory: {kind: static, pose: {t_m: [0, 0, 2]}, frames: " + std::to_string(frames) +
         "}\n";
}

std::string header() {
  const std::string s = kMinimal;
  return s.substr(0, s.find("  - name: board"));
}

}  // namespace

TEST_CASE("a target name that would leave the output folder is refused where it is written", "[scenario]") {
  SECTION("a relative path up") {
    const ParseError e = refused(edited("name: board", "name: ../../../x"));
    CHECK(std::string(e.message) ==
          "targets[0].name: must be usable as a file name (its map is written as <name>.map.yaml), but it "
          "starts with a dot (line 7, column 11)");
    CHECK(std::string(e.path) == "targets[0].name");
  }
  SECTION("an absolute path") {
    const ParseError e = refused(edited("name: board", "name: /tmp/x"));
    CHECK(std::string(e.message).find("targets[0].name: ") == 0);
    CHECK(std::string(e.message).find("holds a '/'") != std::string::npos);
    CHECK(e.line == 7);
    CHECK(e.column == 11);
  }
  SECTION("a hidden file, a backslash, a control character, an over-long name") {
    CHECK(refused(edited("name: board", "name: .hidden")).line == 7);
    CHECK(std::string(refused(edited("name: board", "name: 'a\\b'")).path) == "targets[0].name");
    CHECK(std::string(refused(edited("name: board", "name: \"a\\tb\"")).path) == "targets[0].name");
    CHECK(std::string(refused(edited("name: board", "name: " + std::string(129, 'n'))).path) ==
          "targets[0].name");
  }
  SECTION("a second target's name is checked too, and a plain name with UTF-8 is accepted") {
    CHECK(std::string(refused(std::string(kMinimal) + boardTarget("sub/dir", 1, 1, "DICT_4X4_50")).path) ==
          "targets[1].name");
    CHECK(accepted(edited("name: board", "name: \xc3\xa9tage-2_A.v3")).targets[0].name ==
          "\xc3\xa9tage-2_A.v3");
  }
}

TEST_CASE("a frame too large to render is refused at the camera before a renderer is sized", "[scenario]") {
  SECTION("8192 x 8192 at supersample 8: 2^32 supersampled pixels") {
    const ParseError e =
        refused(edited("resolution: [640, 480]", "resolution: [8192, 8192]\n  supersample: 8"));
    CHECK(std::string(e.path) == "camera.supersample");
    CHECK(e.code == StatusCode::kParseError);
    CHECK(e.line == 5);
    CHECK(std::string(e.message).find("8192 x 8192 pixels at supersample 8 are 4294967296 supersampled") !=
          std::string::npos);
  }
  SECTION("4096 x 4096 at supersample 8, and one row over the limit at supersample 4") {
    CHECK(std::string(
              refused(edited("resolution: [640, 480]", "resolution: [4096, 4096]\n  supersample: 8")).path) ==
          "camera.supersample");
    CHECK(std::string(
              refused(edited("resolution: [640, 480]", "resolution: [2048, 2049]\n  supersample: 4")).path) ==
          "camera.supersample");
  }
  SECTION("the limit itself is accepted: 8192 x 8192 at 1, 2048 x 2048 at 4, 1024 x 1024 at 8") {
    CHECK(accepted(edited("resolution: [640, 480]", "resolution: [8192, 8192]")).camera.camera.width == 8192);
    CHECK(accepted(edited("resolution: [640, 480]", "resolution: [2048, 2048]\n  supersample: 4"))
              .camera.supersample == 4);
    CHECK(accepted(edited("resolution: [640, 480]", "resolution: [1024, 1024]\n  supersample: 8"))
              .camera.supersample == 8);
    static_assert(std::int64_t{8192} * 8192 == kMaxSceneSupersampledPixels);
  }
}

TEST_CASE("the renderer's memory is what scenarioRendererBytes says, within the stated bound", "[scenario]") {
  const SceneSpec spec = accepted(
      edited("resolution: [640, 480]", "resolution: [320, 240]\n  supersample: 4\n  motion_samples: 3"));
  const std::size_t estimate = scenarioRendererBytes(spec);
  const std::size_t supersampled = std::size_t{320} * 240 * 16;
  CHECK(estimate <= static_cast<std::size_t>(kRendererBytesPerSupersampledPixel) * supersampled);
  CHECK(estimate > 24 * supersampled);  // the accumulators, the fine image and the sub-exposure sum
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // Measured: what the allocator hands out while a renderer is sized (large buffers are mapped).
  const struct mallinfo2 before = mallinfo2();
  ScenarioRenderer renderer;
  REQUIRE(renderer.init(spec).ok());
  const struct mallinfo2 after = mallinfo2();
  const double used =
      static_cast<double>((after.uordblks + after.hblkhd) - (before.uordblks + before.hblkhd));
  INFO("estimate " << estimate << " bytes, measured " << used);
  CHECK(used >= 0.98 * static_cast<double>(estimate));
  CHECK(used <= 1.02 * static_cast<double>(estimate));
#endif
}

TEST_CASE("marker, target, sample and truth counts beyond the scene limits are refused", "[scenario]") {
  SECTION("more markers on one target than a map holds") {
    const std::string box =
        "  - name: box\n    kind: box\n    size_m: [1, 1, 1]\n    faces:\n"
        "      - {face: +z, grid: {rows: 32, cols: 17, side_m: 0.01, gap_m: 0.002, dictionary: "
        "DICT_6X6_1000}}\n"
        "      - {face: -z, grid: {rows: 32, cols: 17, side_m: 0.01, gap_m: 0.002, dictionary: "
        "DICT_4X4_1000}}\n"
        "    trajectory: {kind: static, pose: {t_m: [0, 0, 3]}}\n";
    const ParseError e = refused(header() + box);
    CHECK(std::string(e.path) == "targets[0]");
    CHECK(e.code == StatusCode::kCapacityExceeded);
    CHECK(e.line == 7);
    CHECK(std::string(e.message).find("1088 markers, more than 1024 on one target") != std::string::npos);
  }
  SECTION("a marker list longer than a map holds is refused before its entries are read") {
    std::string list;
    for (int i = 0; i < 1025; ++i) list += (i > 0 ? ", " : "") + std::string("{id: 1, side_m: 0.01}");
    const ParseError e = refused(edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
                                        "kind: markers\n    list: [" + list + "]"));
    CHECK(std::string(e.path) == "targets[0].list");
    CHECK(e.code == StatusCode::kCapacityExceeded);
  }
  SECTION("more markers in the scene than its limit, at the target that passes it") {
    std::string text = header();
    for (int i = 0; i < 5; ++i) text += boardTarget("b" + std::to_string(i), 25, 40, "DICT_6X6_1000");
    const ParseError e = refused(text);
    CHECK(std::string(e.path) == "targets[4]");
    CHECK(std::string(e.message).find("5000 markers, more than 4096 in one scene") != std::string::npos);
    std::string four = header();
    for (int i = 0; i < 4; ++i) four += boardTarget("b" + std::to_string(i), 25, 40, "DICT_6X6_1000");
    CHECK(accepted(four).targets.size() == 4);
  }
  SECTION("more targets than the limit") {
    std::string text = header();
    for (int i = 0; i <= kMaxSceneTargets; ++i)
      text += boardTarget("t" + std::to_string(i), 1, 1, "DICT_4X4_50");
    const ParseError e = refused(text);
    CHECK(std::string(e.path) == "targets");
    CHECK(std::string(e.message).find("more than 16 targets") != std::string::npos);
  }
  SECTION("more frames than the limit, refused before the samples are made") {
    const ParseError runs = refused(edited("frames: 2}", "frames: 100000, runs: 2}"));
    CHECK(std::string(runs.path) == "targets[0].trajectory");
    CHECK(runs.code == StatusCode::kCapacityExceeded);
    CHECK(runs.line == 10);
    CHECK(std::string(runs.message).find("200000 frames, more than the scene's limit of 100000") !=
          std::string::npos);
    const ParseError table =
        refused(edited("kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2",
                       "kind: stewart_table, frames_per_pose: 7693"));
    CHECK(std::string(table.message).find("100009 frames") != std::string::npos);  // 13 poses
    CHECK(std::string(refused(edited("frames: 2}", "frames: 100001}")).path) ==
          "targets[0].trajectory.frames");
    CHECK(accepted(edited("frames: 2}", "frames: 50000, runs: 2}")).frames == 100000);
  }
  SECTION("more truth entries (frames x markers) than the limit") {
    const ParseError e = refused(header() + boardTarget("big", 25, 40, "DICT_6X6_1000", 5000));
    CHECK(std::string(e.path) == "targets");
    CHECK(e.code == StatusCode::kCapacityExceeded);
    CHECK(std::string(e.message).find("5000 frames of 1000 markers are 5000000 marker truth entries") !=
          std::string::npos);
    CHECK(accepted(header() + boardTarget("big", 25, 40, "DICT_6X6_1000", 4000)).frames == 4000);
  }
}

TEST_CASE("positions and sizes beyond a bench are refused at their component", "[scenario]") {
  SECTION("a target pose far away") {
    const ParseError e = refused(edited("t_m: [0, 0, 0.5]", "t_m: [0, 0, 1e308]"));
    CHECK(std::string(e.path) == "targets[0].trajectory.pose.t_m[2]");
    CHECK(e.line == 10);
    CHECK(std::string(e.message).find("must hold numbers in [-10000, 10000], not 1e+308") !=
          std::string::npos);
    CHECK(accepted(edited("t_m: [0, 0, 0.5]", "t_m: [0, 0, 10000]")).targets.size() == 1);
  }
  SECTION("a camera pose, a marker's place and a huge angle") {
    CHECK(std::string(refused(edited("fx: 500", "fx: 500\n  pose: {t_m: [-2e4, 0, 0]}")).path) ==
          "camera.pose.t_m[0]");
    CHECK(std::string(refused(edited("rpy_deg: [180, 0, 0]", "rpy_deg: [1e300, 0, 0]")).path) ==
          "targets[0].trajectory.pose.rpy_deg[0]");
    const ParseError marker =
        refused(edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
                       "kind: markers\n    list: [{id: 1, side_m: 0.05, t_m: [1e300, 0, 0]}]"));
    CHECK(std::string(marker.path) == "targets[0].list[0].t_m[0]");
  }
  SECTION("a box, a plate and a marker side of 1e300 m") {
    const ParseError box =
        refused(edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
                       "kind: box\n    size_m: [1e300, 1, 1]\n    faces: [{face: +z, grid: "
                       "{rows: 1, cols: 1, side_m: 0.05}}]"));
    CHECK(std::string(box.path) == "targets[0].size_m[0]");
    CHECK(std::string(refused(edited("side_m: 0.05", "side_m: 1e300")).path) == "targets[0].grid.side_m");
    const ParseError plate = refused(
        edited("kind: board\n    grid: {rows: 2, cols: 2, side_m: 0.05}",
               "kind: markers\n    list: [{id: 1, side_m: 0.05}]\n    plates: [{size_m: [1e300, 1]}]"));
    CHECK(std::string(plate.path) == "targets[0].plates[0].size_m");
  }
}
