// SPDX-License-Identifier: Apache-2.0
// fidpose sim (and the map reader behind fidpose detect) on hostile scene and map files: names that would
// write outside --out, frames too large to render, coordinates beyond a bench, BOMs and NUL bytes. Each is
// refused when the file is read, with its key path, line and column, and nothing is written outside --out.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"

using fidpose::test::lines;
using fidpose::test::readFile;
using fidpose::test::runFidpose;
using fidpose::test::writeFile;
namespace fs = std::filesystem;

namespace {

// A tiny scene (64 x 48 pixels, one 2 x 2 board, two frames), after tools/sim/scenes/board_poses.yaml.
const std::string kTiny = R"(fidpose_scene: 1
name: tiny
camera:
  resolution: [64, 48]
  fx: 60
targets:
  - name: board
    kind: board
    grid: {rows: 2, cols: 2, side_m: 0.05, dictionary: DICT_4X4_50}
    trajectory: {kind: static, pose: {t_m: [0, 0, 0.5], rpy_deg: [180, 0, 0]}, frames: 2}
)";

const std::string kMapHeader = "fidpose_map: 1\nname: board\nversion: 1\nmarkers:\n";

/// kTiny with `from` replaced by `to` (it must occur).
std::string tinyWith(const std::string& from, const std::string& to) {
  std::string s = kTiny;
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

/// Runs fidpose sim on `scene` (written to dir/scene.yaml) into `out`, one frame.
fidpose::test::CliResult sim(const fs::path& dir, const std::string& scene, const fs::path& out,
                             const std::vector<std::string>& more = {"--frames", "1"}) {
  writeFile(dir / "scene.yaml", scene);
  std::vector<std::string> args = {"sim", (dir / "scene.yaml").string(), "--out", out.string(), "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return runFidpose(args);
}

/// The one error line of a refused run, which must name `needle`.
void requireRefusal(const fidpose::test::CliResult& r, int exit_code, const std::string& needle) {
  INFO(r.err);
  CHECK(r.exit_code == exit_code);
  const std::vector<std::string> err = lines(r.err);
  REQUIRE(err.size() == 1);
  CHECK(err[0].find(needle) != std::string::npos);
}

/// How many entries `dir` holds, recursively (0 when it does not exist).
int entries(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) ++n;
  return n;
}

}  // namespace

TEST_CASE("fidpose sim refuses target names that would write outside --out", "[cli][sim]") {
  const fs::path dir = fidpose::test::scratchDir("hostile_names");
  const fs::path out = dir / "a" / "b" / "c" / "out";
  SECTION("a relative path up: ../../../x") {
    const auto r = sim(dir, tinyWith("name: board", "name: ../../../x"), out);
    requireRefusal(r, 1,
                   "scene.yaml: targets[0].name: must be usable as a file name (its map is written as "
                   "<name>.map.yaml), but it starts with a dot (line 7, column 11)");
    CHECK_FALSE(fs::exists(dir / "a" / "x.map.yaml"));
    CHECK(entries(dir / "a") == 0);  // refused before anything is written
  }
  SECTION("an absolute path") {
    const fs::path target = dir / "abs" / "x";
    fs::create_directories(dir / "abs");
    const auto r = sim(dir, tinyWith("name: board", "name: " + target.string()), out);
    requireRefusal(r, 1, "targets[0].name: must be usable as a file name");
    CHECK(r.err.find("holds a '/' (line 7, column 11)") != std::string::npos);
    CHECK_FALSE(fs::exists(target.string() + ".map.yaml"));
    CHECK(entries(dir / "abs") == 0);
  }
}

TEST_CASE("fidpose sim writes every file atomically and only inside --out", "[cli][sim]") {
  const fs::path dir = fidpose::test::scratchDir("hostile_outputs");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  // Symbolic links in --out under the names sim writes: a write that followed them would change the
  // files outside; an atomic write replaces the link itself.
  const char* names[] = {"frame_000000.png", "truth.jsonl", "camera.yaml", "board.map.yaml", "scene.yaml"};
  for (const char* name : names) {
    writeFile(dir / (std::string(name) + ".outside"), "keep me\n");
    fs::create_symlink(dir / (std::string(name) + ".outside"), out / name);
  }
  const auto r = sim(dir, kTiny, out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* name : names) {
    INFO(name);
    CHECK(readFile(dir / (std::string(name) + ".outside")) == "keep me\n");
    CHECK(fs::is_regular_file(fs::symlink_status(out / name)));
  }
  CHECK(readFile(out / "scene.yaml") == kTiny);
  CHECK(lines(readFile(out / "truth.jsonl")).size() == 2);  // the header and the one frame
  // No temporary file is left behind, and nothing else was written.
  int files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
    ++files;
  }
  CHECK(files == 5);
}

TEST_CASE("fidpose sim refuses a frame too large to render before it allocates it", "[cli][sim]") {
  const fs::path dir = fidpose::test::scratchDir("hostile_sizes");
  const fs::path out = dir / "out";
  SECTION("8192 x 8192 at supersample 8") {
    const auto r =
        sim(dir, tinyWith("resolution: [64, 48]", "resolution: [8192, 8192]\n  supersample: 8"), out);
    requireRefusal(
        r, 1,
        "camera.supersample: 8192 x 8192 pixels at supersample 8 are 4294967296 supersampled pixels "
        "a frame, more than the limit of 67108864");
    CHECK(r.err.find("(line 5, column 16)") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("4096 x 4096 at supersample 8") {
    const auto r =
        sim(dir, tinyWith("resolution: [64, 48]", "resolution: [4096, 4096]\n  supersample: 8"), out);
    requireRefusal(r, 1, "camera.supersample: 4096 x 4096 pixels at supersample 8");
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("more frames than the scene limit") {
    const auto r = sim(dir, tinyWith("frames: 2}", "frames: 100000, runs: 3}"), out);
    requireRefusal(r, 1, "targets[0].trajectory: 300000 frames, more than the scene's limit of 100000");
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("--jobs beyond 64, --frames 0, and --frames beyond the scene's frames") {
    requireRefusal(sim(dir, kTiny, out, {"--jobs", "65"}), 2, "--jobs 65: at most 64 jobs");
    requireRefusal(sim(dir, kTiny, out, {"--frames", "0"}), 2, "'--frames' needs a positive integer");
    requireRefusal(sim(dir, kTiny, out, {"--frames", "99999999999"}), 2,
                   "'--frames' needs a positive integer");
    CHECK_FALSE(fs::exists(out));
    const auto all = sim(dir, kTiny, out, {"--frames", "1000", "--jobs", "64"});
    INFO(all.err);
    REQUIRE(all.exit_code == 0);
    CHECK(lines(readFile(out / "truth.jsonl")).size() == 3);  // the scene's two frames
  }
  SECTION("the help states the memory per job") {
    const auto r = runFidpose({"sim", "--help"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("Memory: each job has its own renderer") != std::string::npos);
    CHECK(r.out.find("rendering threads, 1..64") != std::string::npos);
  }
}

TEST_CASE("fidpose sim and fidpose detect refuse coordinates and sizes beyond a bench", "[cli][sim]") {
  const fs::path dir = fidpose::test::scratchDir("hostile_coordinates");
  SECTION("a scene target 1e308 m away") {
    const auto r = sim(dir, tinyWith("t_m: [0, 0, 0.5]", "t_m: [0, 0, 1e308]"), dir / "out");
    requireRefusal(r, 1,
                   "targets[0].trajectory.pose.t_m[2]: must hold numbers in [-10000, 10000], not 1e+308");
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  SECTION("a marker map with t = 1e308 or a side of 1e300") {
    const fs::path out = dir / "frames";
    const auto rendered = sim(dir, kTiny, out);
    INFO(rendered.err);
    REQUIRE(rendered.exit_code == 0);
    const auto detect = [&](const std::string& map_text) {
      writeFile(dir / "hostile.map.yaml", map_text);
      return runFidpose({"detect", (out / "frame_000000.png").string(), "--camera",
                         (out / "camera.yaml").string(), "--map", (dir / "hostile.map.yaml").string(),
                         "--json"});
    };
    requireRefusal(
        detect(kMapHeader + "  - {id: 0, dictionary: DICT_4X4_50, side_m: 0.05, t_m: [0, 0, 1e308], "
                            "q_wxyz: [1, 0, 0, 0]}\n"),
        1, "markers[0].t_m[2]: must be within +-10000 m, not '1e308' (line 5, column 64)");
    requireRefusal(detect(kMapHeader + "  - {id: 0, dictionary: DICT_4X4_50, side_m: 1e300, t_m: [0, 0, 0], "
                                       "q_wxyz: [1, 0, 0, 0]}\n"),
                   1, "markers[0].side_m: must be at most 100 m, not '1e300'");
    // The map sim wrote reads.
    const auto good =
        runFidpose({"detect", (out / "frame_000000.png").string(), "--camera", (out / "camera.yaml").string(),
                    "--map", (out / "board.map.yaml").string(), "--json"});
    INFO(good.err);
    CHECK(good.exit_code == 0);
  }
}

TEST_CASE("scene and map files share one byte rule: a leading BOM is read, a NUL byte refused",
          "[cli][sim]") {
  const fs::path dir = fidpose::test::scratchDir("hostile_bytes");
  const std::string bom = "\xEF\xBB\xBF";
  SECTION("a scene with a byte order mark renders, its copy kept byte for byte") {
    const auto r = sim(dir, bom + kTiny, dir / "out");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(readFile(dir / "out" / "scene.yaml") == bom + kTiny);
    // A wrong value after the mark is placed as without it.
    const auto bad = sim(dir, bom + tinyWith("fx: 60", "fx: -60"), dir / "bad");
    requireRefusal(bad, 1, "camera.fx: must be a number in [1, 1000000], not '-60' (line 5, column 7)");
  }
  SECTION("a scene with a NUL byte is refused at its line and column") {
    const auto r = sim(dir, tinyWith("name: tiny", std::string("name: ti\0ny", 11)), dir / "out");
    requireRefusal(r, 1, "scene.yaml: a NUL byte (line 2, column 9)");
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  SECTION("a map with a byte order mark is read; one with a NUL byte is refused at its place") {
    const fs::path out = dir / "frames";
    const auto rendered = sim(dir, kTiny, out);
    INFO(rendered.err);
    REQUIRE(rendered.exit_code == 0);
    const std::string map = readFile(out / "board.map.yaml");
    const auto detect = [&](const std::string& map_text) {
      writeFile(dir / "bytes.map.yaml", map_text);
      return runFidpose({"detect", (out / "frame_000000.png").string(), "--camera",
                         (out / "camera.yaml").string(), "--map", (dir / "bytes.map.yaml").string(),
                         "--json"});
    };
    const auto with_bom = detect(bom + map);
    INFO(with_bom.err);
    CHECK(with_bom.exit_code == 0);
    CHECK(with_bom.err.empty());
    const std::string nul =
        "fidpose_map: 1\nname: bo" + std::string(1, '\0') + "ard\nversion: 1\nmarkers: []\n";
    requireRefusal(detect(nul), 1, "a NUL byte (line 2, column 9)");
    requireRefusal(
        detect("fidpose_map: 1\n# a comment " + std::string(1, '\0') + " hides the rest\nname: x\n"), 1,
        "a NUL byte (line 2, column 13)");
  }
}
