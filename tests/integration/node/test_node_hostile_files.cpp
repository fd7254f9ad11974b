// SPDX-License-Identifier: Apache-2.0
// The real fidpose-node on the files its config names: --check-config opens and checks each of them (the
// calibration, the initial map, the key files, the store's folder) and lists every problem with its path,
// line and field; a bad or missing initial map stops the start with the same detail; a bench's node makes
// its store's folder; FIFOs are refused at once. Every run has a time limit (timeout -s KILL), so a FIFO
// that is waited on fails the test instead of hanging it.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <fstream>

#include "node_harness.hpp"
#include "support/test_paths.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;

/// The exit status of a run that `timeout -s KILL` ended.
constexpr int kKilled = 137;

/// Runs fidpose-node with `args` under a time limit; its output goes to dir/node.log.
int runNode(const fs::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"/usr/bin/timeout", "-s", "KILL", "60", nodeBinary()};
  argv.insert(argv.end(), args.begin(), args.end());
  return runProgram(argv, dir / "node.log");
}

/// `text` with `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// A bench node (lcm backend) whose files lie beside its config, named by relative paths: camera.yaml
/// and map.yaml (the shipped examples), the key map.key and the store state/map.store (`provision`).
fs::path writeBench(const fs::path& dir, const std::string& provision = "off") {
  const fs::path shipped = sourceDir() / "firmware/config";
  fs::copy_file(shipped / "camera.yaml", dir / "camera.yaml");
  fs::copy_file(shipped / "map.yaml", dir / "map.yaml");
  writeKey(dir / "map.key");
  const fs::path config = dir / "node.yaml";
  std::ofstream(config) << "camera: {backend: lcm, lcm: {max_width: 320, max_height: 240}}\n"
                           "calibration: camera.yaml\n"
                           "map: {initial: map.yaml, store: state/map.store, store_provision: "
                        << provision << ", key: map.key}\n"
                        << "lcm: {url: \"" << kTestLcmUrl << "\"}\n";
  return config;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_CASE("--check-config opens and checks every file the config names", "[node][hostile_files]") {
  const fs::path dir = nodeScratchDir("check_config_files");
  const fs::path config = writeBench(dir);
  const std::string cfg = config.string();
  SECTION("all good: valid, saying what it read and that the store's folder would be made") {
    CHECK(runNode(dir, {"--config", cfg, "--check-config"}) == 0);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(log,
                   "is valid (backend lcm; calibration '" + (dir / "camera.yaml").string() + "': 1280x960"));
    CHECK(contains(log, "map.initial '" + (dir / "map.yaml").string() + "': 4 markers, version 1"));
    CHECK(contains(log, "1 key read"));
    CHECK(contains(log, "map.store: folder '" + (dir / "state").string() +
                            "' is missing and can be created (by fidpose-node --provision"));
    CHECK_FALSE(fs::exists(dir / "state"));  // a check creates nothing
  }
  SECTION("a calibration whose distortion folds inside the image") {
    const std::string text = readText(dir / "camera.yaml");
    std::ofstream(dir / "camera.yaml") << replaced(text, "data: [0, 0, 0, 0, 0]", "data: [-50, 0, 0, 0, 0]");
    CHECK(runNode(dir, {"--config", cfg, "--check-config"}) == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(
        contains(log, "fidpose-node: config '" + cfg + "': calibration: '" + (dir / "camera.yaml").string() +
                          "': distortion_coefficients: not invertible over the image (the radial map folds"));
    CHECK(contains(log, "(line 12, column 1)"));
  }
  SECTION("an initial map with a bad key: its path, field and line") {
    const std::string text = readText(dir / "map.yaml");
    std::ofstream(dir / "map.yaml") << replaced(text, "{id: 2,", "{id: 2, colour: red,");
    CHECK(runNode(dir, {"--config", cfg, "--check-config"}) == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(log, "fidpose-node: config '" + cfg + "': map.initial: '" + (dir / "map.yaml").string() +
                            "': markers[2]"));
    CHECK(contains(log, "colour"));
    CHECK(contains(log, "(line 11, column"));
  }
  SECTION("a key file open to others, and every problem listed, not only the first") {
    fs::permissions(dir / "map.key", fs::perms::group_read | fs::perms::others_read, fs::perm_options::add);
    fs::remove(dir / "map.yaml");
    std::ofstream(dir / "state") << "a file where the store's folder goes";
    CHECK(runNode(dir, {"--config", cfg, "--check-config"}) == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(
        log, "map.initial: cannot open '" + (dir / "map.yaml").string() + "': No such file or directory"));
    CHECK(contains(log,
                   "map.key: key file '" + (dir / "map.key").string() + "': permissions 0644 are too open"));
    CHECK(contains(log, "map.store: folder '" + (dir / "state").string() + "' is not a folder"));
    CHECK_FALSE(contains(log, "is valid"));
  }
  SECTION("a FIFO as the key file is refused at once") {
    fs::remove(dir / "map.key");
    REQUIRE(::mkfifo((dir / "map.key").c_str(), 0600) == 0);
    const int rc = runNode(dir, {"--config", cfg, "--check-config"});
    CHECK(rc != kKilled);
    CHECK(rc == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(
        log, "map.key: key file: '" + (dir / "map.key").string() + "' is not a regular file (it is a FIFO)"));
  }
}

TEST_CASE("initial map bad or missing: fidpose-node prints the path, line and field at start",
          "[node][hostile_files]") {
  const fs::path dir = nodeScratchDir("initial_map_start");
  const std::string cfg = writeBench(dir, "auto").string();
  SECTION("a bad key in a marker") {
    const std::string text = readText(dir / "map.yaml");
    std::ofstream(dir / "map.yaml") << replaced(text, "{id: 2,", "{id: 2, colour: red,");
    CHECK(runNode(dir, {"--config", cfg}) == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(log, "fidpose-node: map.initial: '" + (dir / "map.yaml").string() + "': markers[2]"));
    CHECK(contains(log, "(line 11, column"));
  }
  SECTION("a missing file: the errno's reason") {
    fs::remove(dir / "map.yaml");
    CHECK(runNode(dir, {"--config", cfg}) == 1);
    const std::string log = readText(dir / "node.log");
    INFO(log);
    CHECK(contains(log, "fidpose-node: map.initial: cannot open '" + (dir / "map.yaml").string() +
                            "': No such file or directory"));
  }
}

TEST_CASE("store folder: a bench's node creates its store's folder, with its parents, at start",
          "[node][hostile_files]") {
  const fs::path dir = nodeScratchDir("store_folder_start");
  const fs::path config = dir / "node.yaml";
  writeKey(dir / "map.key");
  std::ofstream(config) << "camera: {backend: sim, sim: {paced: false, buffers: 4}}\n"
                           "map: {store: state/deeper/map.store, store_provision: auto, key: map.key}\n"
                           "lcm: {url: \""
                        << kTestLcmUrl << "\"}\n";
  CHECK(runNode(dir, {"--config", config.string(), "--frames", "3"}) == 0);
  const std::string log = readText(dir / "node.log");
  INFO(log);
  CHECK(contains(
      log, "warning: map.store: folder '" + (dir / "state/deeper").string() + "' was missing: created"));
  CHECK(fs::exists(dir / "state/deeper/map.store.a"));
  CHECK(fs::exists(dir / "state/deeper/map.store.b"));
}

TEST_CASE("FIFOs: fidpose-node --config on a FIFO is refused at once", "[node][hostile_files]") {
  const fs::path dir = nodeScratchDir("config_fifo");
  REQUIRE(::mkfifo((dir / "node.yaml").c_str(), 0600) == 0);
  for (const bool check : {false, true}) {
    INFO("--check-config " << check);
    std::vector<std::string> args = {"--config", (dir / "node.yaml").string()};
    if (check) args.push_back("--check-config");
    const int rc = runNode(dir, args);
    CHECK(rc != kKilled);
    CHECK(rc == 1);
    CHECK(contains(readText(dir / "node.log"), "fidpose-node: config '" + (dir / "node.yaml").string() +
                                                   "' is not a regular file (it is a FIFO)"));
  }
}

}  // namespace
}  // namespace fidpose::test
