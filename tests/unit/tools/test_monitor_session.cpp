// SPDX-License-Identifier: Apache-2.0
// `fidpose monitor`'s session: pose lines throttled on a terminal but never hiding a status change,
// health lines, refusals counted, and a summary with counts per status, latency percentiles and the
// accuracy against the looping scene's truth.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "support/test_paths.hpp"
#include "tools/monitor/monitor_session.hpp"

namespace fidpose::tools {
namespace {

const std::string kScene =
    (fidpose::test::sourceDir() / "tools/sim/scenes").string() + "/mockup_rotation.yaml";

fidpose::pose_t okPose(const Pose& T, std::int64_t seq, int latency_us) {
  fidpose::pose_t m{};
  m.frame_seq = seq;
  m.status = fidpose::pose_t::STATUS_OK;
  const Eigen::Quaterniond q(T.linear());
  m.q_C_T_wxyz[0] = q.w();
  m.q_C_T_wxyz[1] = q.x();
  m.q_C_T_wxyz[2] = q.y();
  m.q_C_T_wxyz[3] = q.z();
  // 2 mm off in x: the truth's x minus this is -2 mm, t_hat - t_true = +2 mm.
  for (int i = 0; i < 3; ++i) m.t_C_T_m[i] = T.translation()[i] + (i == 0 ? 2e-3 : 0.0);
  for (int i = 0; i < 36; ++i) m.cov_C_T[i] = (i % 7 == 0) ? 4e-6 : 0.0;
  m.markers_used = 5;
  m.latency_us = latency_us;
  return m;
}

TEST_CASE("nearest rank quantiles", "[tools][monitor]") {
  std::vector<double> v{5, 1, 4, 2, 3};
  CHECK(nearestRankQuantile(&v, 0.5) == 3);
  CHECK(nearestRankQuantile(&v, 0.99) == 5);
  CHECK(nearestRankQuantile(&v, 0.0) == 1);
  std::vector<double> empty;
  CHECK(std::isnan(nearestRankQuantile(&empty, 0.5)));
}

TEST_CASE("the monitor throttles pose lines but shows every status change", "[tools][monitor]") {
  MonitorOptions options;
  options.max_pose_lines_per_s = 4.0;
  MonitorSession session(nullptr, 0, options);
  const Pose T = Pose::Identity();
  int printed = 0;
  for (int k = 0; k < 30; ++k) {  // 30 poses in one second at 30 fps
    fidpose::pose_t m = okPose(T, k, 1000);
    if (k == 20) m.status = fidpose::pose_t::STATUS_LOST;
    const std::string line = session.onPose(m, 1'000'000 + k * 33'333);
    if (!line.empty()) ++printed;
    if (k == 20) CHECK_THAT(line, Catch::Contains("LOST"));
  }
  CHECK(session.poses() == 30);
  CHECK(printed >= 4);
  CHECK(printed <= 7);  // 4 a second, plus the changes to and from LOST

  MonitorOptions quiet;
  quiet.quiet = true;
  MonitorSession silent(nullptr, 0, quiet);
  CHECK(silent.onPose(okPose(T, 0, 1000), 0).empty());
  CHECK(silent.onHealth(fidpose::health_t{}).empty());
  CHECK(silent.healthMessages() == 1);
  CHECK_FALSE(silent.onRefused("FIDPOSE_POSE", "message fingerprint is not the expected type's").empty());
  CHECK(silent.onRefused("FIDPOSE_POSE", "again").empty());
  CHECK_THAT(silent.summary(), Catch::Contains("refused: 2 message(s) on FIDPOSE_POSE"));
}

TEST_CASE("pose and health lines show the values in millimetres and degrees", "[tools][monitor]") {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.1, -0.02, 1.5);
  const std::string line = poseLine(okPose(T, 42, 12'345));
  CHECK_THAT(line, Catch::Contains("frame 42") && Catch::Contains("OK") && Catch::Contains("102.0") &&
                       Catch::Contains("-20.0") && Catch::Contains("1500.0") &&
                       Catch::Contains("markers 5") && Catch::Contains("latency 12.3 ms") &&
                       Catch::Contains("sigma 2.00 2.00 2.00 mm"));
  fidpose::pose_t lost{};
  lost.status = fidpose::pose_t::STATUS_NO_MARKERS;
  lost.q_C_T_wxyz[0] = NAN;
  CHECK_THAT(poseLine(lost), Catch::Contains("NO_MARKERS") && !Catch::Contains("xyz"));
  fidpose::health_t h{};
  h.capture_state = fidpose::health_t::CAPTURE_STREAMING;
  h.fps = 9.5f;
  h.latency_p50_us = 8000;
  h.latency_p99_us = -1;
  h.map_version = 3;
  CHECK_THAT(healthLine(h), Catch::Contains("STREAMING") && Catch::Contains("fps 9.5") &&
                                Catch::Contains("p50 8.0") && Catch::Contains("p99 n/a") &&
                                Catch::Contains("map v3"));
}

TEST_CASE("the monitor summary compares with the truth of the looping scene", "[tools][monitor]") {
  const LoopTruth truth = LoopTruth::fromScene(kScene);
  MonitorOptions options;
  options.quiet = true;
  MonitorSession session(&truth, 0, options);
  // Two and a half passes, frame 100 missing, every 10th pose LOST; latency 1..150 ms.
  int lost = 0;
  for (int seq = 0; seq < 150; ++seq) {
    if (seq == 100) continue;
    const Pose& T_true = truth.frame(seq % truth.loopFrames()).targets[0].T_C_T;
    fidpose::pose_t m = okPose(T_true, seq, (seq + 1) * 1000);
    if (seq % 10 == 9) {
      m.status = fidpose::pose_t::STATUS_LOST;
      ++lost;
    }
    (void)session.onPose(m, seq * 100'000);
  }
  const std::string s = session.summary();
  INFO(s);
  CHECK_THAT(s, Catch::Contains("149 poses") && Catch::Contains("(1 missing)"));
  CHECK_THAT(s, Catch::Contains("LOST " + std::to_string(lost)) &&
                    Catch::Contains("OK " + std::to_string(149 - lost)));
  CHECK_THAT(s, Catch::Contains("p50 75.00") && Catch::Contains("p99 149.00"));
  // Every OK pose is 2 mm off in x and exact elsewhere: RMS x 2 mm, y and z 0.
  CHECK_THAT(s, Catch::Contains("x 2.000  y 0.000  z 0.000"));
  CHECK_THAT(s, Catch::Contains("mean NEES 1.00"));  // (2 mm / 2 mm)^2
}

}  // namespace
}  // namespace fidpose::tools
