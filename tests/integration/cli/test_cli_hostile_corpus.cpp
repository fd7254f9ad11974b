// SPDX-License-Identifier: Apache-2.0
// Every reader of the host tools and the node, run over every file of the hostile corpus
// (tests/data/hostile/, written by tools/gen/gen_hostile.py; its README says what each file attacks). Each
// run must end on its own (no hang, no signal) and either refuse the file with an error line that names
// it, or read it with a warning that names it. Each reader is also given a FIFO, a symlink loop, a missing
// file and a folder, and must refuse each at once, naming the real cause. Nothing is written into the
// corpus.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "support/test_paths.hpp"

namespace fs = std::filesystem;
using fidpose::test::CliResult;
using fidpose::test::runFidpose;
using fidpose::test::scratchDir;

namespace {

/// Seconds a run may take before it is killed (exit 137): far above a refusal's milliseconds.
constexpr int kTimeoutS = 60;

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fidpose::test::testDataDir() / "hostile")) {
    if (entry.is_regular_file() && entry.path().filename() != "README.md") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// What the good inputs a reader needs beside the hostile one: a rendered scene, its poses, a key.
struct Fixture {
  fs::path dir, scene_dir, truth, poses, camera, map, key, image;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dir = scratchDir("hostile_fixture");
    x.scene_dir = x.dir / "scene";
    const fs::path scene = fidpose::test::sourceDir() / "tools/sim/scenes/single_markers.yaml";
    const CliResult sim =
        runFidpose({"sim", scene.string(), "--out", x.scene_dir.string(), "--frames", "1", "--quiet"});
    INFO(sim.err);
    REQUIRE(sim.exit_code == 0);
    x.truth = x.scene_dir / "truth.jsonl";
    x.camera = x.scene_dir / "camera.yaml";
    x.map = x.scene_dir / "plate.map.yaml";
    x.image = x.scene_dir / "frame_000000.png";
    const CliResult detect =
        runFidpose({"detect", x.image.string(), "--dictionary", "DICT_6X6_250,DICT_APRILTAG_36h11",
                    "--camera", x.camera.string(), "--map", x.map.string(), "--json"});
    INFO(detect.err);
    REQUIRE(detect.exit_code == 0);
    x.poses = x.dir / "poses.jsonl";
    std::ofstream(x.poses) << detect.out;
    x.key = x.dir / "good.key";
    std::ofstream(x.key) << std::string(64, 'a') << "\n";
    fs::permissions(x.key, fs::perms::owner_read | fs::perms::owner_write);  // a key file is closed to others
    return x;
  }();
  return f;
}

/// One reader: the program and its arguments for a hostile file `file`, writing into `out`.
using ReaderArgs = std::vector<std::string> (*)(const Fixture&, const fs::path& file, const fs::path& out);

/// A file that is not a regular file, or no file: made at run time (a FIFO cannot be committed).
struct Special {
  fs::path path;
  std::string cause;  ///< what the error must say
};

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::vector<Special> specials(const fs::path& dir, bool folder_is_input) {
  std::vector<Special> out;
  const fs::path fifo = dir / "input.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);  // nobody writes: a reader that opens it blocking hangs
  out.push_back({fifo, "FIFO"});
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  out.push_back({dir / "loop_a", "symbolic links"});
  out.push_back({dir / "missing.yaml", "No such file"});
  if (!folder_is_input) {
    fs::create_directories(dir / "a_folder");
    out.push_back({dir / "a_folder", "folder"});
  }
  return out;
}

void checkRun(const std::string& reader, const fs::path& file, const std::string& cause, const CliResult& r) {
  const std::string name = file.filename().string();
  INFO(reader << " on " << name << ": exit " << r.exit_code << "\nstderr: " << r.err);
  CHECK(r.exit_code != 137);  // a hang (killed at the time limit)
  CHECK(r.exit_code >= 0);
  CHECK(r.exit_code < 124);  // a signal (a crash, an abort)
  CHECK(r.err.find(name) != std::string::npos);
  if (r.exit_code == 0) CHECK(r.err.find("warning") != std::string::npos);  // read, then with a warning
  if (!cause.empty()) {
    CHECK(r.exit_code != 0);
    CHECK(lower(r.err).find(lower(cause)) != std::string::npos);
  }
}

void runOverCorpus(const std::string& reader, const std::string& program, ReaderArgs make_args,
                   bool folder_is_input = false) {
  const Fixture& f = fixture();
  const fs::path work = scratchDir("hostile_" + reader);
  int run = 0;
  const auto runOne = [&](const fs::path& file, const std::string& cause) {
    const fs::path io = work / ("run" + std::to_string(run++));
    checkRun(reader, file, cause,
             fidpose::test::runProgram(program, make_args(f, file, io / "out"), kTimeoutS));
  };
  for (const fs::path& file : corpus()) runOne(file, "");
  for (const Special& special : specials(work, folder_is_input)) runOne(special.path, special.cause);
  // Nothing written into the corpus.
  const auto listed = fs::directory_iterator(fidpose::test::testDataDir() / "hostile");
  CHECK(static_cast<std::size_t>(std::distance(fs::begin(listed), fs::end(listed))) ==
        corpus().size() + 1);  // + README.md
}

}  // namespace

TEST_CASE("hostile corpus: the image reader (fidpose detect FILE)", "[cli][hostile]") {
  // (A folder is an input of detect: its images.)
  runOverCorpus(
      "image", FIDPOSE_CLI_BINARY,
      [](const Fixture&, const fs::path& file, const fs::path&) {
        return std::vector<std::string>{"detect", file.string()};  // (warnings on stderr: text mode)
      },
      true);
}

TEST_CASE("hostile corpus: the calibration reader (fidpose detect --camera FILE)", "[cli][hostile]") {
  runOverCorpus("camera", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path&) {
    return std::vector<std::string>{"detect",      f.image.string(),  "--camera",
                                    file.string(), "--marker-length", "0.1"};
  });
}

TEST_CASE("hostile corpus: the marker map reader (fidpose detect --map FILE)", "[cli][hostile]") {
  runOverCorpus("map", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path&) {
    return std::vector<std::string>{"detect",          f.image.string(), "--camera",
                                    f.camera.string(), "--map",          file.string()};
  });
}

TEST_CASE("hostile corpus: the scene reader (fidpose sim FILE)", "[cli][hostile]") {
  runOverCorpus("scene", FIDPOSE_CLI_BINARY, [](const Fixture&, const fs::path& file, const fs::path& out) {
    return std::vector<std::string>{"sim", file.string(), "--out", out.string(), "--frames", "1", "--quiet"};
  });
}

TEST_CASE("hostile corpus: the truth reader (fidpose eval --truth FILE)", "[cli][hostile]") {
  runOverCorpus("truth", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path& out) {
    return std::vector<std::string>{"eval",  "--truth",    file.string(),   "--poses", f.poses.string(),
                                    "--out", out.string(), "--monte-carlo", "0"};
  });
}

TEST_CASE("hostile corpus: the pose log reader (fidpose eval --poses FILE)", "[cli][hostile]") {
  runOverCorpus("poses", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path& out) {
    return std::vector<std::string>{"eval",  "--truth",    f.truth.string(), "--poses", file.string(),
                                    "--out", out.string(), "--monte-carlo",  "0"};
  });
}

TEST_CASE("hostile corpus: the LCM log reader (fidpose eval --lcm-log FILE)", "[cli][hostile]") {
  runOverCorpus(
      "lcm_log", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path& out) {
        return std::vector<std::string>{"eval",  "--lcm-log",  file.string(),   "--truth", f.truth.string(),
                                        "--out", out.string(), "--monte-carlo", "0"};
      });
}

TEST_CASE("hostile corpus: the key reader and the upload's map reader (fidpose map upload)",
          "[cli][hostile]") {
  // ttl=0: should a file be taken, the upload stays on this host; a 1 s wait for the ack.
  runOverCorpus("key", FIDPOSE_CLI_BINARY, [](const Fixture& f, const fs::path& file, const fs::path&) {
    return std::vector<std::string>{"map",
                                    "upload",
                                    f.map.string(),
                                    "--key",
                                    file.string(),
                                    "--url",
                                    "udpm://239.255.76.67:7667?ttl=0",
                                    "--timeout",
                                    "1"};
  });
  runOverCorpus("upload_map", FIDPOSE_CLI_BINARY,
                [](const Fixture& f, const fs::path& file, const fs::path&) {
                  return std::vector<std::string>{"map",
                                                  "upload",
                                                  file.string(),
                                                  "--key",
                                                  f.key.string(),
                                                  "--url",
                                                  "udpm://239.255.76.67:7667?ttl=0",
                                                  "--timeout",
                                                  "1"};
                });
}

TEST_CASE("hostile corpus: the node config reader (fidpose-node --config FILE --check-config)",
          "[cli][hostile]") {
  runOverCorpus("node_config", FIDPOSE_NODE_BINARY,
                [](const Fixture&, const fs::path& file, const fs::path&) {
                  return std::vector<std::string>{"--config", file.string(), "--check-config"};
                });
}
