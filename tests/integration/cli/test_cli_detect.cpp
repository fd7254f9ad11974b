// SPDX-License-Identifier: Apache-2.0
// fidpose detect on good inputs: JSON lines that parse and match the photographs' expectations, folders,
// overlays, video frames and a rendered image with exact truth.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_runner.hpp"
#include "detect/quad_fit.hpp"
#include "tools/common/pipeline/synthetic_frames.hpp"

using fidpose::test::jsonLines;
using fidpose::test::realDir;
using fidpose::test::runFidpose;
using fidpose::tools::JsonValue;

namespace {

/// Checks one JSON line against expected.json's entry for that photograph: fields, ids and, when
/// `check_corners`, every corner coordinate within the tolerance.
void checkPhotoLine(const JsonValue& line, const JsonValue& expected_images, double tolerance_px,
                    bool check_corners) {
  const std::string path = line["image"].asString();
  const std::string name = std::filesystem::path(path).filename().string();
  INFO("photograph " << name);
  REQUIRE(expected_images.has(name));
  const JsonValue& expected = expected_images[name];
  const cv::Mat image = cv::imread(path);
  CHECK(line["width"].asInt() == image.cols);
  CHECK(line["height"].asInt() == image.rows);
  CHECK(line["time_ms"].asNumber() >= 0.0);
  CHECK_FALSE(line.has("frame"));

  const auto& markers = line["markers"].asArray();
  std::set<int> found_ids;
  for (const JsonValue& m : markers) {
    found_ids.insert(m["id"].asInt());
    CHECK(m["dictionary"].asString() == expected["dictionary"].asString());
    REQUIRE(m["corners"].size() == 4);
    REQUIRE(m["corner_sigma_px"].size() == 4);
    for (std::size_t k = 0; k < 4; ++k) {
      REQUIRE(m["corners"][k].size() == 2);
      CHECK(m["corner_sigma_px"][k].asNumber() >= 0.0);
    }
    CHECK(m["margin"].asNumber() >= 0.0);
    CHECK(m["margin"].asNumber() <= 1.0);
  }
  std::set<int> expected_ids;
  for (const JsonValue& e : expected["markers"].asArray()) expected_ids.insert(e["id"].asInt());
  CHECK(found_ids == expected_ids);
  CHECK(markers.size() == expected_ids.size());
  if (!check_corners) return;

  for (const JsonValue& e : expected["markers"].asArray()) {
    for (const JsonValue& m : markers) {
      if (m["id"].asInt() != e["id"].asInt()) continue;
      INFO("marker " << e["id"].asInt());
      // expected.json holds OpenCV's pixel-level corners (contour vertices, half a pixel inside the edges
      // where fidpose's corners lie): convert ours to that convention before comparing.
      fidpose::Point2 ours[4], contour_convention[4];
      for (std::size_t k = 0; k < 4; ++k)
        ours[k] = {m["corners"][k][0].asNumber(), m["corners"][k][1].asNumber()};
      REQUIRE(fidpose::offsetQuad(ours, -0.5, contour_convention));
      for (std::size_t k = 0; k < 4; ++k) {
        CHECK(std::abs(contour_convention[k].x - e["corners"][k][0].asNumber()) <= tolerance_px);
        CHECK(std::abs(contour_convention[k].y - e["corners"][k][1].asNumber()) <= tolerance_px);
      }
    }
  }
}

}  // namespace

TEST_CASE("detect --json reports the expected marker ids on the photographs", "[cli]") {
  const JsonValue expected = fidpose::tools::readJsonFile((realDir() / "expected.json").string());
  const double tolerance = expected["tolerance_px"].asNumber();

  SECTION("files given one by one") {
    const auto result = runFidpose({"detect", "--json", "--dictionary", "DICT_6X6_250",
                                    (realDir() / "singlemarkersoriginal.jpg").string(),
                                    (realDir() / "choriginal.jpg").string()});
    INFO(result.err);
    CHECK(result.exit_code == 0);
    CHECK(result.err.empty());
    const auto json = jsonLines(result.out);
    REQUIRE(json.size() == 2);
    CHECK(std::filesystem::path(json[0]["image"].asString()).filename() == "singlemarkersoriginal.jpg");
    for (const JsonValue& line : json) checkPhotoLine(line, expected["images"], tolerance, false);
  }
  SECTION("a folder: its images in name order") {
    const auto result = runFidpose({"detect", "--json", realDir().string()});
    INFO(result.err);
    CHECK(result.exit_code == 0);
    const auto json = jsonLines(result.out);
    REQUIRE(json.size() == 2);
    CHECK(std::filesystem::path(json[0]["image"].asString()).filename() == "choriginal.jpg");
    CHECK(std::filesystem::path(json[1]["image"].asString()).filename() == "singlemarkersoriginal.jpg");
    for (const JsonValue& line : json) checkPhotoLine(line, expected["images"], tolerance, false);
  }
}

TEST_CASE("detect --json corners on the photographs are within expected.json's tolerance", "[cli]") {
  const JsonValue expected = fidpose::tools::readJsonFile((realDir() / "expected.json").string());
  const auto result = runFidpose({"detect", "--json", realDir().string()});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 2);
  for (const JsonValue& line : json) {
    checkPhotoLine(line, expected["images"], expected["tolerance_px"].asNumber(), true);
  }
}

TEST_CASE("detect without --json prints a summary and --draw writes overlays", "[cli]") {
  const auto draw = fidpose::test::scratchDir("draw");
  const auto photo = realDir() / "singlemarkersoriginal.jpg";
  const auto result = runFidpose({"detect", "--draw", draw.string(), photo.string()});
  INFO(result.err);
  CHECK(result.exit_code == 0);
  CHECK(result.out.find("singlemarkersoriginal.jpg") != std::string::npos);
  CHECK(result.out.find("6 markers") != std::string::npos);
  // Named after the input's path without its root (detect --help, --draw).
  const cv::Mat overlay = cv::imread((draw / (photo.relative_path().string() + ".png")).string());
  REQUIRE_FALSE(overlay.empty());
  const cv::Mat input = cv::imread(photo.string());
  CHECK(overlay.size() == input.size());
  CHECK(cv::norm(overlay, input, cv::NORM_L1) > 0.0);  // something was drawn
}

TEST_CASE("detect reports rendered markers at their true corners", "[cli]") {
  fidpose::tools::SyntheticSpec spec;
  spec.width = 800;
  spec.height = 600;
  spec.markers = 6;
  spec.side_px_min = 60.0;
  spec.side_px_max = 150.0;
  spec.max_tilt_rad = 0.6;
  fidpose::tools::SyntheticRenderer renderer;
  const auto frame = renderer.render(spec, 77);
  REQUIRE(frame.truth.size() >= 4);
  const auto dir = fidpose::test::scratchDir("synthetic");
  const auto path = dir / "scene.png";
  REQUIRE(cv::imwrite(path.string(), frame.grey));

  const auto result = runFidpose({"detect", "--json", "--dictionary", "DICT_APRILTAG_36h11", path.string()});
  INFO(result.err);
  CHECK(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  const auto& markers = json[0]["markers"].asArray();
  CHECK(markers.size() == frame.truth.size());
  for (const auto& truth : frame.truth) {
    INFO("marker " << truth.id);
    bool found = false;
    for (const JsonValue& m : markers) {
      if (m["id"].asInt() != truth.id) continue;
      found = true;
      CHECK(m["dictionary"].asString() == "DICT_APRILTAG_36h11");
      // OpenCV's pixel convention and corner order, end to end: each corner near its true position.
      for (std::size_t k = 0; k < 4; ++k) {
        CHECK(std::abs(m["corners"][k][0].asNumber() - truth.corners[k].x) < 0.3);
        CHECK(std::abs(m["corners"][k][1].asNumber() - truth.corners[k].y) < 0.3);
      }
    }
    CHECK(found);
  }
}

TEST_CASE("detect reads the frames of a video", "[cli]") {
  const auto dir = fidpose::test::scratchDir("video");
  const auto path = dir / "clip.avi";
  const cv::Mat photo = cv::imread((realDir() / "singlemarkersoriginal.jpg").string());
  REQUIRE_FALSE(photo.empty());
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5.0, photo.size());
    if (!writer.isOpened()) {
      WARN("this OpenCV cannot write MJPG/AVI; video input not tested");
      return;
    }
    for (int i = 0; i < 3; ++i) writer.write(photo);
  }
  const auto result = runFidpose({"detect", "--json", path.string()});
  INFO(result.err);
  CHECK(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 3);
  for (std::size_t i = 0; i < json.size(); ++i) {
    CHECK(json[i]["frame"].asInt() == static_cast<int>(i));
    CHECK(json[i]["image"].asString() == path.string());
    // MJPG recompression moves edges a little; the markers are still all there.
    CHECK(json[i]["markers"].size() == 6);
  }
}

TEST_CASE("detect handles an input larger than the first one (the detector is created anew)", "[cli]") {
  fidpose::tools::SyntheticSpec spec;
  spec.width = 3000;
  spec.height = 1700;
  spec.markers = 4;
  spec.side_px_min = 80.0;
  spec.side_px_max = 200.0;
  spec.max_tilt_rad = 0.5;
  fidpose::tools::SyntheticRenderer renderer;
  const auto frame = renderer.render(spec, 5);
  REQUIRE(frame.truth.size() == 4);
  const auto dir = fidpose::test::scratchDir("large");
  const auto large = dir / "large.png";
  REQUIRE(cv::imwrite(large.string(), frame.grey));
  const auto small = realDir() / "singlemarkersoriginal.jpg";

  const auto result = runFidpose({"detect", "--json", "--dictionary", "DICT_6X6_250,DICT_APRILTAG_36h11",
                                  small.string(), large.string()});
  INFO(result.err);
  CHECK(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 2);
  CHECK(json[0]["markers"].size() == 6);
  CHECK(json[1]["width"].asInt() == 3000);
  CHECK(json[1]["height"].asInt() == 1700);
  CHECK(json[1]["markers"].size() == 4);
  for (const JsonValue& m : json[1]["markers"].asArray())
    CHECK(m["dictionary"].asString() == "DICT_APRILTAG_36h11");
}
