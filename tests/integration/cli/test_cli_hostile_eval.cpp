// SPDX-License-Identifier: Apache-2.0
// fidpose eval under bad input, end to end: truth and poses of different scenes, forged covariances,
// Monte Carlo counts and jobs past their limits, and inputs that are not regular files (a folder, a FIFO,
// a symbolic link loop, a missing file). Each refusal is immediate and names the file and the cause.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "tools/common/io/json_value.hpp"

using fidpose::test::lines;
using fidpose::test::readFile;
using fidpose::test::runFidpose;
using fidpose::test::writeFile;
using fidpose::tools::JsonValue;

namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A static plate of four markers, small enough to render and detect in a blink.
std::string tinyScene(const std::string& name, int width, int height, int seed, double distance_m) {
  const double fx = width * 0.9;
  std::ostringstream s;
  s << "fidpose_scene: 1\nname: " << name << "\nseed: " << seed << "\ncamera:\n  resolution: [" << width
    << ", " << height << "]\n  fx: " << fx << "\n  sensor: {blur_sigma_px: 0.6, read_noise_dn: 1}\n"
    << "targets:\n  - name: plate\n    kind: markers\n    list:\n"
    << "      - {id: 1, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [-0.04, -0.04, 0]}\n"
    << "      - {id: 2, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.04, -0.04, 0]}\n"
    << "      - {id: 3, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [-0.04, 0.04, 0]}\n"
    << "      - {id: 4, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.04, 0.04, 0]}\n"
    << "    plates:\n      - {size_m: [0.2, 0.2], reflectance: 0.85}\n"
    << "    trajectory: {kind: static, pose: {t_m: [0, 0, " << distance_m
    << "], rpy_deg: [180, 20, 0]}, frames: 2}\n";
  return s.str();
}

struct Rendered {
  fs::path truth;  ///< DIR/truth.jsonl
  fs::path poses;  ///< fidpose detect --json of DIR
};

// fidpose sim of `scene` into root/name, then fidpose detect --json of its frames into root/name.jsonl.
Rendered render(const fs::path& root, const std::string& name, const std::string& scene) {
  const fs::path dir = root / name;
  writeFile(root / (name + ".yaml"), scene);
  const auto sim =
      runFidpose({"sim", (root / (name + ".yaml")).string(), "--out", dir.string(), "--frames", "2"});
  INFO(sim.err);
  REQUIRE(sim.exit_code == 0);
  const auto detect = runFidpose({"detect", dir.string(), "--camera", (dir / "camera.yaml").string(), "--map",
                                  (dir / "plate.map.yaml").string(), "--json"});
  INFO(detect.err);
  REQUIRE(detect.exit_code == 0);
  REQUIRE(lines(detect.out).size() == 2);
  writeFile(root / (name + ".jsonl"), detect.out);
  return {dir / "truth.jsonl", root / (name + ".jsonl")};
}

fidpose::test::CliResult eval(const fs::path& truth, const fs::path& poses, const fs::path& out,
                              std::vector<std::string> more = {"--monte-carlo", "0"}) {
  std::vector<std::string> args{"eval",         "--truth", truth.string(), "--poses",
                                poses.string(), "--out",   out.string()};
  args.insert(args.end(), more.begin(), more.end());
  return runFidpose(args);
}

// The value of `name`'s column in a CSV row of frames.csv (no quoted commas in these columns).
std::vector<std::string> splitCsv(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!row.empty() && row.back() == ',') cells.emplace_back();
  return cells;
}

// The JSON line `line` of a pose log with every entry of its target covariance replaced by `entry(i)`.
template <typename Entry>
std::string forgeCovariance(const std::string& line, Entry entry) {
  const std::size_t cov = line.find("\"cov\": [", line.find("\"target\": {"));
  REQUIRE(cov != std::string::npos);
  const std::size_t start = cov + 8;
  const std::size_t end = line.find(']', start);
  std::string values;
  for (int i = 0; i < 36; ++i) values += (i == 0 ? "" : ", ") + entry(i);
  return line.substr(0, start) + values + line.substr(end);
}

}  // namespace

TEST_CASE("fidpose eval refuses truth and poses of different scenes", "[cli][eval][hostile]") {
  const fs::path root = fidpose::test::scratchDir("hostile_eval_scenes");
  const Rendered a = render(root, "a", tinyScene("tiny-a", 640, 480, 3, 0.4));
  const Rendered same_size = render(root, "b", tinyScene("tiny-b", 640, 480, 4, 0.5));
  const Rendered other_size = render(root, "c", tinyScene("tiny-c", 800, 600, 3, 0.4));

  SECTION("the poses of the truth's own scene are evaluated") {
    const auto r = eval(a.truth, a.poses, root / "rep_a");
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(contains(r.out, "scene 'tiny-a'"));
  }
  SECTION("another image size is named with both files") {
    const auto r = eval(a.truth, other_size.poses, root / "rep_c");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "'" + other_size.poses.string() + "' and '" + a.truth.string() +
                              "' are not of the same scene"));
    CHECK(contains(r.err, "is 800x600, the frames of scene 'tiny-a' are 640x480"));
    CHECK_FALSE(fs::exists(root / "rep_c" / "report.md"));
  }
  SECTION("the same size from another render: the images' folder holds another scene's truth") {
    const auto r = eval(a.truth, same_size.poses, root / "rep_b");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "'" + same_size.poses.string() + "' and '" + a.truth.string() +
                              "' are not of the same scene"));
    CHECK(contains(r.err, "scene 'tiny-b' vs 'tiny-a'"));
    CHECK(contains(r.err, "seed 4 vs 3"));
    CHECK_FALSE(fs::exists(root / "rep_b" / "report.md"));
  }
  SECTION("a copy of the same render is accepted") {
    fs::copy(a.truth.parent_path(), root / "a_copy", fs::copy_options::recursive);
    const auto r = eval(root / "a_copy" / "truth.jsonl", a.poses, root / "rep_copy");
    INFO(r.err);
    CHECK(r.exit_code == 0);
  }
}

TEST_CASE("fidpose eval flags covariances that are not positive definite, finite or sane",
          "[cli][eval][hostile]") {
  const fs::path root = fidpose::test::scratchDir("hostile_eval_covariance");
  const Rendered a = render(root, "a", tinyScene("tiny-a", 640, 480, 3, 0.4));
  std::vector<std::string> log = lines(readFile(a.poses));
  REQUIRE(log.size() == 2);
  for (const std::string& line : log) REQUIRE(!JsonValue::parse(line)["target"].isNull());

  // Frame 0: a negative variance; frame 1: 1e300 on the diagonal.
  log[0] = forgeCovariance(log[0],
                           [](int i) { return std::string(i % 7 == 0 ? (i == 0 ? "-1e-6" : "1e-6") : "0"); });
  log[1] = forgeCovariance(log[1], [](int i) { return std::string(i % 7 == 0 ? "1e300" : "0"); });
  writeFile(root / "forged.jsonl", log[0] + "\n" + log[1] + "\n");

  const auto r = eval(a.truth, root / "forged.jsonl", root / "rep");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // A warning on stderr naming both frames and why.
  CHECK(contains(r.err, "warning: 2 pose(s) with an unusable covariance"));
  CHECK(contains(r.err, "frame 0 (not positive definite (smallest eigenvalue -1e-06))"));
  CHECK(contains(r.err, "frame 1 (absurdly large (variance 1e+300))"));
  // The terminal summary and the report count and name them.
  CHECK(contains(r.out, "2 pose(s) with an unusable covariance"));
  const std::string md = readFile(root / "rep" / "report.md");
  CHECK(contains(md, "**Unusable covariances**: 2 pose(s)"));
  CHECK(contains(md, "frame 1 (absurdly large"));
  // frames.csv: a cov_problem column; no sigma or NEES from such a covariance (no 1e153).
  const std::vector<std::string> rows = lines(readFile(root / "rep" / "frames.csv"));
  REQUIRE(rows.size() == 3);
  const std::vector<std::string> header = splitCsv(rows[0]);
  auto column = [&header](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    FAIL("no column " << name);
    return std::size_t{0};
  };
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string> cells = splitCsv(rows[k]);
    REQUIRE(cells.size() == header.size());
    CHECK(cells[column("has_estimate")] == "1");
    CHECK(cells[column("sigma_x_mm")].empty());
    CHECK(cells[column("PU_mm")].empty());
    CHECK(cells[column("nees")].empty());
    CHECK_FALSE(cells[column("err_x_mm")].empty());
  }
  CHECK(contains(splitCsv(rows[1])[column("cov_problem")], "not positive definite"));
  CHECK(contains(splitCsv(rows[2])[column("cov_problem")], "absurdly large"));

  SECTION("an honest covariance is not flagged") {
    const auto honest = eval(a.truth, a.poses, root / "rep_honest");
    REQUIRE(honest.exit_code == 0);
    CHECK_FALSE(contains(honest.err, "unusable covariance"));
    const std::vector<std::string> honest_rows = lines(readFile(root / "rep_honest" / "frames.csv"));
    REQUIRE(honest_rows.size() == 3);
    CHECK(splitCsv(honest_rows[1])[column("cov_problem")].empty());
    CHECK_FALSE(splitCsv(honest_rows[1])[column("sigma_x_mm")].empty());
  }
}

TEST_CASE("fidpose eval reads the noise model of the poses and refuses a forged one",
          "[cli][eval][hostile]") {
  const fs::path root = fidpose::test::scratchDir("hostile_eval_noise_model");
  const Rendered a = render(root, "a", tinyScene("tiny-a", 640, 480, 3, 0.4));
  std::vector<std::string> log = lines(readFile(a.poses));
  REQUIRE(log.size() == 2);
  const auto r = eval(a.truth, a.poses, root / "rep");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(contains(readFile(root / "rep" / "report.md"), "## Noise model"));
  CHECK(
      contains(readFile(root / "rep" / "report.md"), "- **Edge shift**: where the pose rests on two square"));
  CHECK(
      contains(r.out,
               "noise model: corners from the edge fits' residuals (correlation-robust over 8 px stretches), "
               "tone curve gamma 1"));

  const std::size_t at = log[1].find("\"variance_factor\": ");
  REQUIRE(at != std::string::npos);
  const std::size_t end = log[1].find_first_of(",}", at);
  writeFile(root / "forged.jsonl",
            log[0] + "\n" + log[1].substr(0, at) + "\"variance_factor\": -2" + log[1].substr(end) + "\n");
  const auto forged = eval(a.truth, root / "forged.jsonl", root / "rep_forged");
  CHECK(forged.exit_code == 1);
  CHECK(contains(forged.err, "target.variance_factor is not a positive number"));
  CHECK(contains(forged.err, "forged.jsonl"));
  CHECK_FALSE(fs::exists(root / "rep_forged" / "report.md"));
}

TEST_CASE("fidpose eval checks Monte Carlo counts and jobs against their limits when parsed",
          "[cli][eval][hostile]") {
  const fs::path root = fidpose::test::scratchDir("hostile_eval_limits");
  const Rendered a = render(root, "a", tinyScene("tiny-a", 640, 480, 3, 0.4));

  SECTION("--jobs past the limit") {
    const auto r = eval(a.truth, a.poses, root / "rep", {"--jobs", "40000"});
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "--jobs: 40000 is more than the limit of 256"));
  }
  SECTION("--monte-carlo past the limit") {
    const auto r = eval(a.truth, a.poses, root / "rep", {"--monte-carlo", "1000000000"});
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "--monte-carlo: 1000000000 realisations is more than the limit of 100000"));
  }
  SECTION("--monte-carlo written as 1e9") {
    const auto r = eval(a.truth, a.poses, root / "rep", {"--monte-carlo", "1e9"});
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "--monte-carlo: '1e9' is not a count >= 0 (at most 100000)"));
  }
  SECTION("--help states the limits and the memory per job") {
    const auto r = runFidpose({"eval", "--help"});
    CHECK(r.exit_code == 0);
    CHECK(contains(r.out, "at most 100000"));
    CHECK(contains(r.out, "at most 256"));
    CHECK(contains(r.out, "bytes"));
    CHECK(contains(r.out, "per job"));
  }
  SECTION("a small Monte Carlo prints its memory per job") {
    const auto r =
        eval(a.truth, a.poses, root / "rep", {"--monte-carlo", "2", "--mc-frames", "1", "--jobs", "2"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    // 640 x 480 at supersample 1: the renderer's ~28 bytes per pixel and 9 more, 10.9 MB (rounded up).
    CHECK(contains(r.err, "Monte Carlo: 2 job(s) of ~11 MB each (640x480, supersample 1)"));
  }
  SECTION("jobs whose memory exceeds the machine's are refused before any render") {
    // The same frames claimed by an 8192 x 8192 scene at supersample 1 with motion blur (the largest frame
    // a scene may have is 2^26 supersampled pixels): over 2 GB a job, over 500 GB for 256 jobs.
    const fs::path dir = a.truth.parent_path();
    std::string scene = readFile(dir / "scene.yaml");
    const std::string resolution = "resolution: [640, 480]";
    REQUIRE(contains(scene, resolution));
    scene.replace(scene.find(resolution), resolution.size(), "resolution: [8192, 8192]");
    scene.replace(scene.find("  sensor:"), 0, "  supersample: 1\n  motion_samples: 3\n  exposure_s: 0.01\n");
    writeFile(dir / "scene.yaml", scene);
    const std::string size = "\"width\": 640, \"height\": 480";
    const std::string big = "\"width\": 8192, \"height\": 8192";
    std::string truth = readFile(a.truth);
    REQUIRE(contains(truth, size));
    truth.replace(truth.find(size), size.size(), big);
    writeFile(dir / "truth_big.jsonl", truth);
    std::string poses = readFile(a.poses);
    for (std::size_t at; (at = poses.find(size)) != std::string::npos;) poses.replace(at, size.size(), big);
    writeFile(root / "big.jsonl", poses);
    const auto r = eval(dir / "truth_big.jsonl", root / "big.jsonl", root / "rep_big",
                        {"--monte-carlo", "256", "--mc-frames", "1", "--jobs", "256"});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "--jobs 256: 256 Monte Carlo jobs of "));
    CHECK(contains(r.err, "more than the machine's"));
    CHECK_FALSE(contains(r.err, "realisations..."));
  }
  SECTION("fidpose bench --monte-carlo checks its count too") {
    const auto r = runFidpose(
        {"bench", "--monte-carlo", "--scene", (root / "a.yaml").string(), "--realisations", "1000000000"});
    CHECK(r.exit_code == 2);
    CHECK(contains(r.err, "--realisations: 1000000000 is more than the limit of 100000"));
  }
}

TEST_CASE("fidpose eval opens only regular files and names the real cause", "[cli][eval][hostile]") {
  const fs::path root = fidpose::test::scratchDir("hostile_eval_files");
  const Rendered a = render(root, "a", tinyScene("tiny-a", 640, 480, 3, 0.4));
  const fs::path fifo = root / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  fs::create_symlink(root / "loop_b", root / "loop_a");
  fs::create_symlink(root / "loop_a", root / "loop_b");

  SECTION("a folder as --truth") {
    const auto r = eval(root / "a", a.poses, root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err,
                   "the truth file: '" + (root / "a").string() + "' is not a regular file (it is a folder)"));
    CHECK_FALSE(contains(r.err, "empty"));
  }
  SECTION("a FIFO as --truth is refused at once, not waited on") {
    const auto r = eval(fifo, a.poses, root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "the truth file: '" + fifo.string() + "' is not a regular file (it is a FIFO)"));
  }
  SECTION("a FIFO as --poses") {
    const auto r = eval(a.truth, fifo, root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err,
                   "the pipeline's output: '" + fifo.string() + "' is not a regular file (it is a FIFO)"));
  }
  SECTION("a symbolic link loop") {
    const auto r = eval(root / "loop_a", a.poses, root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err,
                   "cannot open '" + (root / "loop_a").string() + "': too many levels of symbolic links"));
  }
  SECTION("a missing poses file") {
    const auto r = eval(a.truth, root / "none.jsonl", root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "the pipeline's output: cannot open '" + (root / "none.jsonl").string() +
                              "': No such file or directory"));
  }
  SECTION("an empty truth file is called empty") {
    writeFile(root / "empty.jsonl", "");
    const auto r = eval(root / "empty.jsonl", a.poses, root / "rep");
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, "the truth file is empty"));
  }
  // Permission: the tests run as root, who reads a mode-000 file, so that refusal (open's EACCES, named
  // by readTextFile as "cannot open 'x': Permission denied") is not exercised here.
}
