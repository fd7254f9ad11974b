// SPDX-License-Identifier: Apache-2.0
// `fidpose eval --lcm-log`: poses of a node recorded in an LCM log (written here with LCM's own
// lcm_eventlog_write_event) are read back, paired with the truth of the scene frame they show (looped
// passes included) and compared; damaged logs are refused with an error naming what is wrong.
#include <catch2/catch.hpp>

#include <lcm/eventlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "geometry/so3.hpp"
#include "metrology/pose_errors.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/message_rules.hpp"
#include "support/test_paths.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/evaluation/lcm_log_poses.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/io/lcm_log_reader.hpp"
#include "tools/eval/eval_command.hpp"

namespace fidpose::tools {
namespace {

namespace fs = std::filesystem;

const std::string kScene =
    (fidpose::test::sourceDir() / "tools/sim/scenes").string() + "/mockup_rotation.yaml";

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fidpose_test_lcm_log_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The covariance every synthetic pose reports: 1 mm, 2 mm, 3 mm and 0.05, 0.05, 0.1 deg (sigmas).
Matrix6d syntheticCovariance() {
  Vector6d sigma;
  sigma << 1e-3, 2e-3, 3e-3, 0.05 * M_PI / 180, 0.05 * M_PI / 180, 0.1 * M_PI / 180;
  return sigma.cwiseProduct(sigma).asDiagonal();
}

// A pose message whose error is `e` in DESIGN.md's convention ([t_true - t_hat; rotvec(R_true R_hat^T)]).
fidpose::pose_t poseWithError(const Pose& T_true, const Vector6d& e, std::int64_t frame_seq) {
  fidpose::pose_t m{};
  m.utime = 1000 + frame_seq * 100000;
  m.frame_seq = frame_seq;
  m.status = fidpose::pose_t::STATUS_OK;
  const Eigen::Matrix3d R_hat = expSO3(-e.tail<3>()) * T_true.linear();
  const Eigen::Vector3d t_hat = T_true.translation() - e.head<3>();
  Eigen::Quaterniond q(R_hat);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  m.q_C_T_wxyz[0] = q.w();
  m.q_C_T_wxyz[1] = q.x();
  m.q_C_T_wxyz[2] = q.y();
  m.q_C_T_wxyz[3] = q.z();
  for (int i = 0; i < 3; ++i) m.t_C_T_m[i] = t_hat[i];
  const Matrix6d cov = syntheticCovariance();
  for (int i = 0; i < 36; ++i) m.cov_C_T[i] = cov(i / 6, i % 6);
  m.markers_used = 6;
  m.points_used = 24;
  m.reproj_rms_px = 0.2;
  m.alpha_rad = 0.3;
  m.beta_rad = 0.4;
  m.alpha2_rad = NAN;
  m.alpha3_rad = 0.5;
  m.long_z_m = 0.1;
  m.transv_x_m = 0.2;
  m.dist_bar_m = 0.15;
  m.n_points = 24;
  m.dist_bc_m = 1.6;
  m.latency_us = 12000 + static_cast<std::int32_t>(frame_seq);
  return m;
}

fidpose::pose_t lostPose(std::int64_t frame_seq) {
  fidpose::pose_t m{};
  m.frame_seq = frame_seq;
  m.status = fidpose::pose_t::STATUS_LOST;
  for (double& v : m.q_C_T_wxyz) v = NAN;
  for (double& v : m.t_C_T_m) v = NAN;
  for (double& v : m.cov_C_T) v = NAN;
  return m;
}

template <typename Msg>
std::vector<std::uint8_t> encoded(const Msg& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  REQUIRE(platform::encodeInto(msg, std::span<std::uint8_t>(bytes)).ok());
  return bytes;
}

class LogWriter {
 public:
  explicit LogWriter(const fs::path& path) : log_(lcm_eventlog_create(path.c_str(), "w")) {
    REQUIRE(log_ != nullptr);
  }
  ~LogWriter() { close(); }
  void write(const std::string& channel, const std::vector<std::uint8_t>& data) {
    lcm_eventlog_event_t e{};
    e.eventnum = next_++;
    e.timestamp = 1'700'000'000'000'000LL + e.eventnum * 1000;
    e.channellen = static_cast<std::int32_t>(channel.size());
    e.datalen = static_cast<std::int32_t>(data.size());
    e.channel = const_cast<char*>(channel.c_str());
    e.data = const_cast<std::uint8_t*>(data.data());
    REQUIRE(lcm_eventlog_write_event(log_, &e) == 0);
  }
  void close() {
    if (log_ != nullptr) lcm_eventlog_destroy(log_);
    log_ = nullptr;
  }

 private:
  lcm_eventlog_t* log_;
  std::int64_t next_ = 0;
};

// Two passes and a bit of the scene's trajectory: frame_seq 0 .. 2 * frames + 9, errors drawn from the
// reported covariance (fixed seed), a LOST pose every 25th frame, health messages in between.
struct SyntheticRun {
  int poses = 0;
  int lost = 0;
  std::vector<Vector6d> errors;  ///< per pose message in order (zero for LOST ones)
};

SyntheticRun writeRun(const fs::path& path, const LoopTruth& truth) {
  SyntheticRun run;
  std::mt19937 rng(20261212);
  std::normal_distribution<double> normal;
  const Eigen::LLT<Matrix6d> llt(syntheticCovariance());
  LogWriter log(path);
  const int total = 2 * truth.loopFrames() + 10;
  for (int seq = 0; seq < total; ++seq) {
    Vector6d z;
    for (int i = 0; i < 6; ++i) z[i] = normal(rng);
    if (seq % 25 == 24) {
      log.write("FIDPOSE_POSE", encoded(lostPose(seq)));
      run.errors.push_back(Vector6d::Zero());
      ++run.lost;
    } else {
      const Vector6d e = llt.matrixL() * z;
      const Pose& T_true = truth.frame(truth.sceneFrame(seq)).targets[0].T_C_T;
      log.write("FIDPOSE_POSE", encoded(poseWithError(T_true, e, seq)));
      run.errors.push_back(e);
    }
    ++run.poses;
    if (seq % 10 == 0) {
      fidpose::health_t h{};
      h.frames_processed = seq;
      log.write("FIDPOSE_HEALTH", encoded(h));
    }
  }
  return run;
}

TEST_CASE("the truth of a looping sim scene repeats with the scene's frames", "[tools][lcm_log]") {
  const LoopTruth truth = LoopTruth::fromScene(kScene);
  REQUIRE(truth.loopFrames() == 60);
  CHECK(truth.sceneFrame(0) == 0);
  CHECK(truth.sceneFrame(59) == 59);
  CHECK(truth.sceneFrame(60) == 0);
  CHECK(truth.sceneFrame(125) == 5);
  CHECK(truth.sceneFrame(-1) == -1);
  CHECK(truth.sceneFrame(25, 20) == 5);
  CHECK(truth.sceneFrame(70, 100) == -1);  // a period longer than the truth: frames past it have none
  // The trajectory moves: frames differ, a frame and its next loop are the same.
  const Pose& a = truth.frame(0).targets[0].T_C_T;
  const Pose& b = truth.frame(30).targets[0].T_C_T;
  CHECK((a.translation() - b.translation()).norm() > 0.05);
  CHECK(truth.chooseTarget("") == 0);
  CHECK(truth.truthFrames() == 60);
  CHECK_THROWS_AS(truth.chooseTarget("nothing"), ToolError);
}

TEST_CASE("poses of an LCM log are paired with the truth of their scene frame and compared",
          "[tools][lcm_log]") {
  const fs::path dir = tempDir("pairing");
  const LoopTruth truth = LoopTruth::fromScene(kScene);
  const SyntheticRun run = writeRun(dir / "run.lcmlog", truth);

  int health = 0;
  std::string warning;
  const std::int64_t events =
      readLcmLog((dir / "run.lcmlog").string(), "FIDPOSE_HEALTH",
                 [&](const LcmLogEvent& e) { health += e.channel == "FIDPOSE_HEALTH"; }, &warning);
  CHECK(warning.empty());
  CHECK(health == (run.poses + 9) / 10);
  CHECK(events == run.poses + health);

  const std::vector<NodePose> poses = readNodePoses((dir / "run.lcmlog").string(), "FIDPOSE_POSE", &warning);
  REQUIRE(static_cast<int>(poses.size()) == run.poses);
  CHECK(poses[61].msg.frame_seq == 61);
  CHECK(poses[61].event_number > poses[60].event_number);

  const PairedPoses paired = pairWithTruth(poses, truth);
  REQUIRE(static_cast<int>(paired.log.size()) == run.poses);
  CHECK(paired.skipped == 0);
  // Frame 65 shows scene frame 5: the same truth as frame 5, but a record of its own (numbered by frame_seq).
  CHECK(paired.truth.frames[65].frame == 65);
  CHECK(paired.truth.frames[65].targets[0].T_C_T.isApprox(paired.truth.frames[5].targets[0].T_C_T));
  CHECK(paired.truth.frames[65].image != paired.truth.frames[5].image);
  CHECK_FALSE(paired.log[24].target.has_value());
  CHECK(paired.log[24].target_error == "LOST");

  MarkerMap map;
  REQUIRE(map.init(1).ok());
  const std::vector<FrameResult> results = evaluateNodePoses(paired, 0, map, "run.lcmlog");
  REQUIRE(static_cast<int>(results.size()) == run.poses);
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].has_estimate) continue;
    // The comparison recovers the injected error exactly (micrometre / microradian level).
    INFO("frame " << i << ": error " << results[i].errors.error.transpose() << " injected "
                  << run.errors[i].transpose());
    CHECK((results[i].errors.error - run.errors[i]).norm() < 1e-9);
  }
  REQUIRE(results[3].influence.has_value());
  CHECK(results[3].influence->dist_bc_m == Approx(1.6));
  CHECK_FALSE(results[3].influence->alpha2_rad.has_value());

  const SequenceSummary s = summarise(results);
  CHECK(s.frames == run.poses);
  CHECK(s.estimated == run.poses - run.lost);
  // Errors drawn from the reported covariance: an honest estimator, mean NEES near 6, coverage near 95 %.
  REQUIRE(s.consistency.has_value());
  CHECK(s.consistency->mean_nees == Approx(6.0).margin(1.0));
  CHECK(s.consistency->fraction_inside_95 == Approx(0.95).margin(0.05));
  REQUIRE(s.position_mm[2].has_value());
  CHECK(s.position_mm[2]->rms == Approx(3.0).margin(0.5));
}

TEST_CASE("an LCM log cut inside its last event is read up to it with a warning, and corruption is refused",
          "[tools][lcm_log]") {
  const fs::path dir = tempDir("damage");
  const LoopTruth truth = LoopTruth::fromScene(kScene);
  const fs::path good = dir / "good.lcmlog";
  writeRun(good, truth);
  const auto size = fs::file_size(good);
  const auto noop = [](const LcmLogEvent&) {};
  std::string warning;
  const std::int64_t whole = readLcmLog(good.string(), "", noop, &warning);
  CHECK(warning.empty());
  REQUIRE(whole > 2);
  std::int64_t last_offset = 0;
  std::string last_channel;
  readLcmLog(
      good.string(), "",
      [&](const LcmLogEvent& e) {
        last_offset = e.offset;
        last_channel = e.channel;
      },
      &warning);

  SECTION("cut inside the last message, at every length of it") {
    const fs::path cut = dir / "cut.lcmlog";
    // Every length from just past the last event's start to one byte short of the whole file.
    for (auto length = static_cast<std::uintmax_t>(last_offset) + 1; length < size; length += 3) {
      fs::remove(cut);
      fs::copy_file(good, cut);
      fs::resize_file(cut, length);
      std::int64_t seen = 0;
      const std::int64_t events = readLcmLog(
          cut.string(), "", [&](const LcmLogEvent&) { ++seen; }, &warning);
      INFO("cut at " << length << " of " << size << " bytes");
      CHECK(events == whole - 1);
      CHECK(seen == whole - 1);
      CHECK_THAT(warning, Catch::Contains("cut.lcmlog") && Catch::Contains("last event is cut short") &&
                              Catch::Contains("byte " + std::to_string(last_offset)));
    }
    fs::remove(cut);
    fs::copy_file(good, cut);
    fs::resize_file(cut, size - 7);
    const std::vector<NodePose> poses = readNodePoses(cut.string(), "FIDPOSE_POSE", &warning);
    CHECK_THAT(warning, Catch::Contains("cut short"));
    std::string full_warning;
    const std::size_t all_poses = readNodePoses(good.string(), "FIDPOSE_POSE", &full_warning).size();
    CHECK(full_warning.empty());
    CHECK(poses.size() == all_poses - (last_channel == "FIDPOSE_POSE" ? 1 : 0));
  }
  SECTION("cut inside an event header") {
    const fs::path cut = dir / "cut_header.lcmlog";
    fs::copy_file(good, cut);
    std::ofstream(cut, std::ios::binary | std::ios::app).write("\xED\xA1\xDA\x01\x00\x00", 6);
    CHECK(readLcmLog(cut.string(), "", noop, &warning) == whole);
    CHECK_THAT(warning, Catch::Contains("header: 6 of 28 bytes"));
    // Two bytes of a sync word are a cut header too; two other bytes are garbage.
    const fs::path two = dir / "two.lcmlog";
    fs::copy_file(good, two);
    std::ofstream(two, std::ios::binary | std::ios::app).write("\xED\xA1", 2);
    CHECK(readLcmLog(two.string(), "", noop, &warning) == whole);
    CHECK_THAT(warning, Catch::Contains("cut short"));
    const fs::path junk = dir / "junk.lcmlog";
    fs::copy_file(good, junk);
    std::ofstream(junk, std::ios::binary | std::ios::app).write("ab", 2);
    CHECK_THROWS_WITH(readLcmLog(junk.string(), "", noop, &warning), Catch::Contains("corrupt"));
  }
  SECTION("garbage in the middle") {
    const fs::path bad = dir / "bad.lcmlog";
    fs::copy_file(good, bad);
    std::int64_t tenth = 0;
    readLcmLog(
        good.string(), "",
        [&](const LcmLogEvent& e) {
          if (e.event_number == 10) tenth = e.offset;
        },
        &warning);
    REQUIRE(tenth > 0);
    {
      // Over the 10th event's header: garbage where its sync word should be.
      std::fstream f(bad, std::ios::binary | std::ios::in | std::ios::out);
      f.seekp(static_cast<std::streamoff>(tenth));
      const std::string junk(64, 'x');
      f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
    CHECK_THROWS_WITH(readLcmLog(bad.string(), "", noop, &warning),
                      Catch::Contains("corrupt") && Catch::Contains("byte " + std::to_string(tenth)));
  }
  SECTION("not a log at all") {
    const fs::path text = dir / "text.lcmlog";
    std::ofstream(text) << "hello\n";
    CHECK_THROWS_WITH(readLcmLog(text.string(), "", noop, &warning), Catch::Contains("not an LCM log"));
    CHECK_THROWS_WITH(readLcmLog((dir / "missing").string(), "", noop, &warning),
                      Catch::Contains("cannot open"));
  }
  SECTION("a message on the pose channel that is not a pose") {
    const fs::path wrong = dir / "wrong.lcmlog";
    {
      LogWriter log(wrong);
      log.write("FIDPOSE_POSE", encoded(poseWithError(Pose::Identity(), Vector6d::Zero(), 0)));
      fidpose::health_t h{};
      log.write("FIDPOSE_POSE", encoded(h));
    }
    CHECK_THROWS_WITH(readNodePoses(wrong.string(), "FIDPOSE_POSE", &warning),
                      Catch::Contains("event 1") && Catch::Contains("not a valid pose_t"));
  }
  SECTION("no pose channel in the log") {
    const fs::path other = dir / "other.lcmlog";
    {
      LogWriter log(other);
      fidpose::health_t h{};
      log.write("FIDPOSE_HEALTH", encoded(h));
    }
    CHECK_THROWS_WITH(
        readNodePoses(other.string(), "FIDPOSE_POSE", &warning),
        Catch::Contains("no event on the pose channel") && Catch::Contains("FIDPOSE_HEALTH (1)"));
  }
}

TEST_CASE("fidpose eval writes its report from an LCM log and a scene", "[tools][lcm_log]") {
  const fs::path dir = tempDir("eval");
  const LoopTruth truth = LoopTruth::fromScene(kScene);
  writeRun(dir / "run.lcmlog", truth);
  const Subcommand& eval = evalSubcommand();
  const int rc = eval.run({"--lcm-log", (dir / "run.lcmlog").string(), "--scene", kScene, "--out",
                           (dir / "report").string(), "--monte-carlo", "0"});
  CHECK(rc == 0);
  CHECK(fs::exists(dir / "report" / "report.md"));
  CHECK(fs::exists(dir / "report" / "inputs" / "camera.yaml"));
  CHECK(fs::exists(dir / "report" / "inputs" / "mockup.map.yaml"));
  CHECK_THROWS_AS(eval.run({"--lcm-log", (dir / "run.lcmlog").string(), "--out", (dir / "r2").string()}),
                  UsageError);
  CHECK_THROWS_AS(eval.run({"--lcm-log", (dir / "run.lcmlog").string(), "--scene", kScene, "--poses", "x",
                            "--out", (dir / "r3").string()}),
                  UsageError);
  CHECK_THROWS_WITH(eval.run({"--lcm-log", (dir / "run.lcmlog").string(), "--scene", kScene, "--prefix",
                              "NODE2", "--out", (dir / "r4").string(), "--monte-carlo", "0"}),
                    Catch::Contains("NODE2_FIDPOSE_POSE"));
}

TEST_CASE("a truth file cut short keeps the scene's period and has no truth past its end",
          "[tools][lcm_log]") {
  const fs::path dir = tempDir("short_truth");
  const LoopTruth scene = LoopTruth::fromScene(kScene);
  fs::copy_file(kScene, dir / "scene.yaml");
  TruthHeader header = scene.file().header;
  header.scene = "scene.yaml";
  header.frames = 10;
  std::ofstream out(dir / "truth.jsonl");
  out << truthHeaderLine(header) << "\n";
  for (int k = 0; k < 10; ++k) out << truthFrameLine(scene.frame(k)) << "\n";
  out.close();
  const LoopTruth cut = LoopTruth::fromTruthFile((dir / "truth.jsonl").string());
  CHECK(cut.truthFrames() == 10);
  CHECK(cut.loopFrames() == 60);
  CHECK(cut.sceneFrame(63) == 3);
  CHECK(cut.sceneFrame(15) == -1);
  CHECK(cut.frame(3).targets[0].T_C_T.isApprox(scene.frame(3).targets[0].T_C_T, 1e-9));
}

}  // namespace
}  // namespace fidpose::tools
