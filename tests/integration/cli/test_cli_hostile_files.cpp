// SPDX-License-Identifier: Apache-2.0
// fidpose on hostile files: a calibration whose distortion cannot be inverted over the image, and FIFOs
// given where a file is read (--camera, --map, map upload's MAP and --key). Each run has a time limit: a
// FIFO that is waited on ends in SIGKILL, not in a hung test.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.hpp"
#include "support/test_paths.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;

/// Seconds a run may take before it is killed: far above a refusal's milliseconds.
constexpr int kTimeLimitS = 30;
/// The exit status of a run `timeout -s KILL` ended.
constexpr int kKilled = 137;

/// `text` with `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// A valid 1280x960 calibration (the node's example) with `k1` as its first coefficient.
fs::path calibrationWithK1(const fs::path& dir, const std::string& k1) {
  const std::string text = readFile(sourceDir() / "firmware/config/camera.yaml");
  const fs::path path = dir / ("cam_k1_" + k1 + ".yaml");
  std::ofstream(path) << replaced(text, "data: [0, 0, 0, 0, 0]", "data: [" + k1 + ", 0, 0, 0, 0]");
  return path;
}

}  // namespace

TEST_CASE("distortion not invertible over the image: fidpose detect --camera refuses the file",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_distortion");
  const fs::path image = realDir() / "singlemarkersoriginal.jpg";
  SECTION("k1 = -50: the radial map folds inside the image") {
    const fs::path cam = calibrationWithK1(dir, "-50");
    const CliResult r = runProgram(
        FIDPOSE_CLI_BINARY, {"detect", "--camera", cam.string(), "--marker-length", "0.05", image.string()},
        kTimeLimitS);
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("'" + cam.string() +
                     "': distortion_coefficients: not invertible over the image (the radial "
                     "map folds at r = 0.08") != std::string::npos);
    CHECK(r.err.find("k1 = -50") != std::string::npos);
  }
  SECTION("k1 = 1e300: refused as absurd, with the key path") {
    const fs::path cam = calibrationWithK1(dir, "1e300");
    const CliResult r = runProgram(
        FIDPOSE_CLI_BINARY, {"detect", "--camera", cam.string(), "--marker-length", "0.05", image.string()},
        kTimeLimitS);
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(
              "distortion_coefficients.data[0]: k1 = 1e+300 is not a plausible distortion coefficient") !=
          std::string::npos);
  }
  SECTION("a file without an image size is checked at each image's size") {
    // No size in the file (as OpenCV's tutorial calibration): k1 = -0.2 folds at r = 1.29, distorted radius
    // 0.86, beyond a 640x480 image's corners (0.66) and inside a 1280x960 one's (1.88).
    const fs::path cam = dir / "no_size.yml";
    std::ofstream(cam) << "camera_matrix: {rows: 3, cols: 3, data: [628, 0, 324, 0, 628, 261, 0, 0, 1]}\n"
                          "distortion_coefficients: {rows: 1, cols: 5, data: [-0.2, 0, 0, 0, 0]}\n";
    const fs::path small = dir / "small.png";
    const fs::path large = dir / "large.png";
    REQUIRE(cv::imwrite(small.string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))));
    REQUIRE(cv::imwrite(large.string(), cv::Mat(960, 1280, CV_8UC1, cv::Scalar(128))));
    const CliResult r = runProgram(
        FIDPOSE_CLI_BINARY,
        {"detect", "--camera", cam.string(), "--marker-length", "0.05", small.string(), large.string()},
        kTimeLimitS);
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("'" + cam.string() +
                     "': distortion_coefficients: not invertible over the image (the radial "
                     "map folds at r = 1.29") != std::string::npos);
    CHECK(r.err.find("for 1280x960 images") != std::string::npos);
    CHECK(r.err.find("640x480") == std::string::npos);
    const CliResult good = runProgram(
        FIDPOSE_CLI_BINARY, {"detect", "--camera", cam.string(), "--marker-length", "0.05", small.string()},
        kTimeLimitS);
    INFO(good.err);
    CHECK(good.exit_code == 0);
  }
}

TEST_CASE("FIFOs given as --camera, --map, the map and --key are refused at once", "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_fifo");
  const fs::path fifo = dir / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const fs::path image = realDir() / "singlemarkersoriginal.jpg";
  const fs::path cam = realDir() / "tutorial_camera_params.yml";
  const fs::path map = sourceDir() / "firmware/config/map.yaml";
  const fs::path key = dir / "map.key";
  std::ofstream(key) << "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef\n";
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
  const std::string refused = "'" + fifo.string() + "' is not a regular file (it is a FIFO)";
  struct Case {
    const char* what;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {"detect --camera", {"detect", "--camera", fifo.string(), "--marker-length", "0.05", image.string()}},
      {"detect --map", {"detect", "--camera", cam.string(), "--map", fifo.string(), image.string()}},
      {"map upload MAP", {"map", "upload", fifo.string(), "--key", key.string(), "--timeout", "1"}},
      {"map upload --key", {"map", "upload", map.string(), "--key", fifo.string(), "--timeout", "1"}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const CliResult r = runProgram(FIDPOSE_CLI_BINARY, c.args, kTimeLimitS);
    INFO(r.err);
    CHECK(r.exit_code != kKilled);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(refused) != std::string::npos);
  }
}

}  // namespace fidpose::test
