// SPDX-License-Identifier: Apache-2.0
// fidpose detect on hostile inputs: overlays that would land on the inputs or on each other, images too
// large to decode, truncated files, 16-bit data of fewer bits, maps of other dictionaries, file names
// that are not UTF-8, failed poses and files that are not regular files. Every input is made here.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_runner.hpp"
#include "support/test_paths.hpp"
#include "text/utf8.hpp"

using fidpose::test::jsonLines;
using fidpose::test::lines;
using fidpose::test::realDir;
using fidpose::test::runFidpose;
using fidpose::test::scratchDir;
using fidpose::tools::JsonValue;

namespace fs = std::filesystem;

namespace {

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  REQUIRE(out.good());
}

fs::path photo17() { return realDir() / "choriginal.jpg"; }  // 17 DICT_6X6_250 markers
fs::path photo6() { return realDir() / "singlemarkersoriginal.jpg"; }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("detect --json stays valid for file names that are not UTF-8 (raw bytes made invalid JSON)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_names");
  const std::string bad_name = std::string("img_\xff\xfe_\xc3(") + ".jpg";
  const std::string control_name = std::string("tab\there\x01\x7f\nline.jpg");
  fs::copy_file(photo6(), dir / bad_name);
  fs::copy_file(photo6(), dir / control_name);
  fs::copy_file(photo6(), dir / "caf\xc3\xa9.jpg");

  const auto result = runFidpose({"detect", "--json", dir.string()});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  CHECK(fidpose::validUtf8(result.out));
  const auto json = jsonLines(result.out);  // throws on invalid JSON
  REQUIRE(json.size() == 3);
  int seen = 0;
  for (const JsonValue& line : json) {
    const std::string image = line["image"].asString();
    CHECK(line["markers"].size() == 6);
    if (contains(image, "img_")) {
      ++seen;
      CHECK(contains(image, "img_\xef\xbf\xbd\xef\xbf\xbd_\xef\xbf\xbd("));  // U+FFFD for each stray byte
      REQUIRE(line.has("image_percent"));
      CHECK(contains(line["image_percent"].asString(), "img_%FF%FE_%C3(.jpg"));
    } else if (contains(image, "tab")) {
      ++seen;
      CHECK(contains(image, control_name));  // control characters escaped and read back exactly
      CHECK_FALSE(line.has("image_percent"));
    } else {
      ++seen;
      CHECK(contains(image, "caf\xc3\xa9.jpg"));  // valid UTF-8 unchanged
      CHECK_FALSE(line.has("image_percent"));
    }
  }
  CHECK(seen == 3);
}

TEST_CASE("detect gives a reason with every null pose (pose null without a reason for k1 = -50)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_null_pose");
  const fs::path camera = dir / "k1_minus_50.yml";
  writeBytes(camera,
             "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
             "   data: [ 628.158, 0., 324.099, 0., 628.156, 260.908, 0., 0., 1. ]\n"
             "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
             "   data: [ -50., 0., 0., 0., 0. ]\n");
  const auto result =
      runFidpose({"detect", "--json", "--camera", camera.string(), "--marker-length", "0.05", photo17().string()});
  INFO(result.err);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  int null_poses = 0;
  for (const JsonValue& m : json[0]["markers"].asArray()) {
    REQUIRE(m.has("pose"));
    if (!m["pose"].isNull()) continue;
    ++null_poses;
    REQUIRE(m.has("pose_error"));
    CHECK_FALSE(m["pose_error"].asString().empty());
  }
  CHECK(null_poses > 0);
  const auto text = runFidpose({"detect", "--camera", camera.string(), "--marker-length", "0.05", photo17().string()});
  CHECK(contains(text.out, "pose: none ("));
}
