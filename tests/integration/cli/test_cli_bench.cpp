// SPDX-License-Identifier: Apache-2.0
// The software test bench end to end: fidpose sim renders a short mock-up trajectory with its truth,
// fidpose detect estimates the poses, fidpose eval compares them with the truth and runs a Monte Carlo;
// and bad scene files and mismatched truth and pose files give clear errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "cli_runner.hpp"

using fidpose::test::jsonLines;
using fidpose::test::lines;
using fidpose::test::readFile;
using fidpose::test::runFidpose;
using fidpose::test::writeFile;
using fidpose::tools::JsonValue;

namespace {

std::vector<std::string> splitCsv(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!row.empty() && row.back() == ',') cells.emplace_back();
  return cells;
}

// A mock-up box turning slowly in front of the camera, no calibration or placement error: the pipeline's
// errors are then its own and must stay within the uncertainty it reports.
const char* kMockup = R"(fidpose_scene: 1
name: test-mockup
seed: 21
camera:
  resolution: [960, 720]
  fx: 850
  frame_rate_hz: 10
  exposure_s: 0.004
  motion_samples: 3
  supersample: 4
  sensor: {black_level: 20, white_level: 230, blur_sigma_px: 0.6, read_noise_dn: 1.5, gain_e_per_dn: 6}
background: {kind: uniform, reflectance: 0.25}
targets:
  - name: mockup
    kind: box
    size_m: [0.40, 0.30, 0.30]
    faces:
      - {face: +z, grid: {rows: 2, cols: 3, side_m: 0.08, gap_m: 0.035, first_id: 0}}
      - {face: -x, grid: {rows: 2, cols: 2, side_m: 0.08, gap_m: 0.035, first_id: 10}}
    trajectory:
      kind: rotation_slide
      start: {t_m: [0, 0, 1.4], rpy_deg: [180, -25, 0]}
      axis: [0, 1, 0]
      pivot_m: [0, 0, 1.4]
      rate_deg_s: 4
      slide: [0, 0, -1]
      speed_m_s: 0.02
      frames: 12
)";

struct Bench {
  std::filesystem::path dir;
  fidpose::test::CliResult sim, detect;
};

// Renders the test mock-up and runs detect on it, once per process.
const Bench& bench() {
  static const Bench b = [] {
    Bench r;
    r.dir = fidpose::test::scratchDir("bench");
    writeFile(r.dir / "scene.yaml", kMockup);
    r.sim = runFidpose({"sim", (r.dir / "scene.yaml").string(), "--out", (r.dir / "frames").string()});
    r.detect = runFidpose({"detect", (r.dir / "frames").string(), "--camera",
                           (r.dir / "frames/camera.yaml").string(), "--map",
                           (r.dir / "frames/mockup.map.yaml").string(), "--json"});
    writeFile(r.dir / "poses.jsonl", r.detect.out);
    return r;
  }();
  return b;
}

}  // namespace

TEST_CASE("fidpose sim writes the frames with their truth, calibration and map", "[cli][bench]") {
  const Bench& b = bench();
  INFO(b.sim.err);
  REQUIRE(b.sim.exit_code == 0);
  const std::vector<JsonValue> truth = jsonLines(readFile(b.dir / "frames/truth.jsonl"));
  REQUIRE(truth.size() == 13);
  CHECK(truth[0]["frames"].asInt() == 12);
  CHECK(truth[0]["targets"][0]["map"].asString() == "mockup.map.yaml");
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const JsonValue& f = truth[k];
    CHECK(f["frame"].asInt() == static_cast<int>(k - 1));
    CHECK(f["utime"].asNumber() == Approx(1e5 * (k - 1)));
    const cv::Mat image =
        cv::imread((b.dir / "frames" / f["image"].asString()).string(), cv::IMREAD_UNCHANGED);
    REQUIRE(!image.empty());
    CHECK(image.cols == 960);
    CHECK(image.rows == 720);
    CHECK(image.type() == CV_8UC1);
    // Both faces turn toward the camera: ten markers drawn.
    CHECK(f["targets"][0]["markers"].size() == 10);
  }
  // Rendering is deterministic: the same scene renders the same bytes.
  const std::filesystem::path again = b.dir / "again";
  REQUIRE(runFidpose({"sim", (b.dir / "scene.yaml").string(), "--out", again.string(), "--frames", "2",
                      "--jobs", "1"})
              .exit_code == 0);
  CHECK(readFile(again / "frame_000001.png") == readFile(b.dir / "frames/frame_000001.png"));
  CHECK(readFile(b.dir / "frames/scene.yaml") == kMockup);
}

TEST_CASE("the detected corners of a rendered frame lie on the truth's exact corners", "[cli][bench]") {
  const Bench& b = bench();
  INFO(b.detect.err);
  REQUIRE(b.detect.exit_code == 0);
  const std::vector<JsonValue> truth = jsonLines(readFile(b.dir / "frames/truth.jsonl"));
  const std::vector<JsonValue> poses = jsonLines(b.detect.out);
  REQUIRE(poses.size() == 12);
  double sum2 = 0.0;
  int n = 0;
  for (const JsonValue& p : poses) {
    const std::string name = std::filesystem::path(p["image"].asString()).filename().string();
    const JsonValue* frame = nullptr;
    for (std::size_t k = 1; k < truth.size(); ++k) {
      if (truth[k]["image"].asString() == name) frame = &truth[k];
    }
    REQUIRE(frame != nullptr);
    const JsonValue& markers = (*frame)["targets"][0]["markers"];
    CHECK(p["markers"].size() >= 6);
    CHECK(p["markers"].size() <= markers.size());
    for (const JsonValue& m : p["markers"].asArray()) {
      // The front face's markers (ids 0-5, 20-30 degrees from the line of sight). The side face at 65
      // degrees foreshortens its markers' cells to under 2 px; their corners are off by up to a pixel
      // and the pose stage leaves them out (its consensus and chi-square tests), which the eval test's
      // NEES bounds check.
      if (m["id"].asInt() >= 10) continue;
      for (const JsonValue& t : markers.asArray()) {
        if (t["id"].asInt() != m["id"].asInt()) continue;
        for (std::size_t c = 0; c < 4; ++c) {
          const double dx = m["corners"][c][0].asNumber() - t["corners"][c][0].asNumber();
          const double dy = m["corners"][c][1].asNumber() - t["corners"][c][1].asNumber();
          sum2 += dx * dx + dy * dy;
          ++n;
        }
      }
    }
    CHECK_FALSE(p["target"].isNull());
  }
  REQUIRE(n >= 12 * 6 * 4);
  CHECK(std::sqrt(sum2 / n) < 0.15);  // px: noise 1.5 grey, blur 0.6 px, 60-90 px markers
}

TEST_CASE("fidpose eval reports errors within the pipeline's uncertainty and an honest Monte Carlo",
          "[cli][bench]") {
  const Bench& b = bench();
  const std::filesystem::path report = b.dir / "report";
  const auto r = runFidpose({"eval", "--truth", (b.dir / "frames/truth.jsonl").string(), "--poses",
                             (b.dir / "poses.jsonl").string(), "--out", report.string(), "--monte-carlo",
                             "200", "--mc-frame", "5"});
  INFO(r.out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("report.md") != std::string::npos);
  CHECK(std::filesystem::exists(report / "report.md"));
  // Every frame's error lies within its 99.9 % ellipsoid (chi-square, 6 dof).
  const std::vector<std::string> rows = lines(readFile(report / "frames.csv"));
  REQUIRE(rows.size() == 13);
  const std::vector<std::string> header = [&] {
    std::vector<std::string> h;
    std::stringstream ss(rows[0]);
    for (std::string cell; std::getline(ss, cell, ',');) h.push_back(cell);
    return h;
  }();
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    FAIL("no column " << name);
    return std::size_t{0};
  };
  const std::size_t nees_col = column("nees");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream ss(rows[i]);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() > nees_col);
    INFO(rows[i]);
    CHECK(std::stod(cells[nees_col]) < 22.458);
  }
  // The Monte Carlo: 200 renders of frame 5; its 95 % ellipsoid holds 90-99 % of the estimates and the
  // mean NEES is 6 within 20 % (the mean of 200 chi-square(6) values has a standard deviation of 0.245).
  const std::vector<std::string> mc = lines(readFile(report / "monte_carlo.csv"));
  REQUIRE(mc.size() == 7);  // header and six axes
  const std::vector<std::string> mc_header = splitCsv(mc[0]);
  const std::vector<std::string> mc_row = splitCsv(mc[1]);
  REQUIRE(mc_row.size() == mc_header.size());
  std::map<std::string, std::string> cell;
  for (std::size_t i = 0; i < mc_header.size(); ++i) cell[mc_header[i]] = mc_row[i];
  CHECK(cell["frame"] == "5");
  CHECK(cell["estimated"] == "200");
  const double inside = std::stod(cell["inside_95_ellipsoid"]);
  const double nees = std::stod(cell["mean_nees"]);
  CHECK(inside >= 0.90);
  CHECK(inside <= 0.99);
  CHECK(nees > 4.8);
  CHECK(nees < 7.2);
  for (std::size_t k = 1; k < mc.size(); ++k) {
    const std::vector<std::string> row = splitCsv(mc[k]);
    for (std::size_t i = 0; i < mc_header.size(); ++i) cell[mc_header[i]] = row[i];
    INFO(mc[k]);
    CHECK(std::stod(cell["std_over_sigma"]) > 0.8);  // actual dispersion against the propagated sigma
    CHECK(std::stod(cell["std_over_sigma"]) < 1.25);
  }
  const std::string md = readFile(report / "report.md");
  CHECK(md.find("Monte Carlo") != std::string::npos);
  CHECK(md.find("LongZ") != std::string::npos);
  CHECK(r.out.find("Monte Carlo") != std::string::npos);
  // The report names the noise model the poses were computed with (fidpose detect records it).
  CHECK(md.find("## Noise model") != std::string::npos);
  CHECK(md.find("tone_gamma 1") != std::string::npos);
  CHECK(r.out.find("noise model: corners from the edge fits' residuals") != std::string::npos);
}

TEST_CASE("bad scene files and mismatched truth and pose files give clear errors", "[cli][bench]") {
  const Bench& b = bench();
  const std::filesystem::path dir = fidpose::test::scratchDir("bench_errors");
  SECTION("a scene file with a wrong value names its line and key") {
    std::string bad = kMockup;
    bad.replace(bad.find("side_m: 0.08"), 12, "side_m: -0.08");
    writeFile(dir / "bad.yaml", bad);
    const auto r = runFidpose({"sim", (dir / "bad.yaml").string(), "--out", (dir / "out").string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("(line 18, column ") != std::string::npos);
    CHECK(r.err.find("bad.yaml: targets[0].faces[0].grid.side_m: must be a number in") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "truth.jsonl"));
  }
  SECTION("a missing scene file") {
    const auto r = runFidpose({"sim", (dir / "none.yaml").string(), "--out", (dir / "out").string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("none.yaml") != std::string::npos);
  }
  SECTION("poses of another sequence") {
    writeFile(dir / "other.jsonl",
              "{\"image\": \"elsewhere/photo_1.png\", \"markers\": [], \"target\": null}\n");
    const auto r = runFidpose({"eval", "--truth", (b.dir / "frames/truth.jsonl").string(), "--poses",
                               (dir / "other.jsonl").string(), "--out", (dir / "rep").string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("other.jsonl: line 1: image 'photo_1.png' is not a frame of the truth file") !=
          std::string::npos);
  }
  SECTION("poses without a target (detect run without --map)") {
    writeFile(dir / "nomap.jsonl", "{\"image\": \"frame_000000.png\", \"markers\": []}\n");
    const auto r = runFidpose({"eval", "--truth", (b.dir / "frames/truth.jsonl").string(), "--poses",
                               (dir / "nomap.jsonl").string(), "--out", (dir / "rep").string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("--map") != std::string::npos);
  }
  SECTION("a truncated truth file") {
    const std::string truth = readFile(b.dir / "frames/truth.jsonl");
    writeFile(dir / "truth.jsonl", truth.substr(0, truth.find('\n', truth.find('\n') + 1) + 1));
    const auto r = runFidpose({"eval", "--truth", (dir / "truth.jsonl").string(), "--poses",
                               (b.dir / "poses.jsonl").string(), "--out", (dir / "rep").string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("announces 12 frames, the file holds 1") != std::string::npos);
  }
  SECTION("a target the scene does not have") {
    const auto r =
        runFidpose({"eval", "--truth", (b.dir / "frames/truth.jsonl").string(), "--poses",
                    (b.dir / "poses.jsonl").string(), "--out", (dir / "rep").string(), "--target", "moon"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("no target 'moon'") != std::string::npos);
  }
}
