// SPDX-License-Identifier: Apache-2.0
#include "tools/common/evaluation/lcm_log_poses.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <span>

#include "platform/lcm/fixed_encoder.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/lcm_log_reader.hpp"

namespace fidpose::tools {
namespace {

std::optional<double> finiteOrEmpty(double v) {
  if (std::isfinite(v)) return v;
  return std::nullopt;
}

std::string frameName(std::int64_t frame_seq) { return "frame_seq_" + std::to_string(frame_seq); }

}  // namespace

const char* poseStatusName(std::int8_t status) {
  switch (status) {
    case fidpose::pose_t::STATUS_OK: return "OK";
    case fidpose::pose_t::STATUS_PREDICTED: return "PREDICTED";
    case fidpose::pose_t::STATUS_NO_MARKERS: return "NO_MARKERS";
    case fidpose::pose_t::STATUS_TOO_FEW_POINTS: return "TOO_FEW_POINTS";
    case fidpose::pose_t::STATUS_NOT_CONVERGED: return "NOT_CONVERGED";
    case fidpose::pose_t::STATUS_AMBIGUOUS: return "AMBIGUOUS";
    case fidpose::pose_t::STATUS_LOST: return "LOST";
    case fidpose::pose_t::STATUS_NO_MAP: return "NO_MAP";
    default: return "UNKNOWN";
  }
}

Pose poseOf(const fidpose::pose_t& msg) {
  Eigen::Quaterniond q(msg.q_C_T_wxyz[0], msg.q_C_T_wxyz[1], msg.q_C_T_wxyz[2], msg.q_C_T_wxyz[3]);
  Pose T = Pose::Identity();
  if (q.norm() > 0.0) T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(msg.t_C_T_m[0], msg.t_C_T_m[1], msg.t_C_T_m[2]);
  return T;
}

Matrix6d covarianceOf(const fidpose::pose_t& msg) {
  Matrix6d cov;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) cov(i, j) = msg.cov_C_T[6 * i + j];
  }
  return cov;
}

std::vector<NodePose> readNodePoses(const std::string& path, const std::string& channel,
                                    std::string* warning) {
  std::vector<NodePose> out;
  std::map<std::string, int> others;
  readLcmLog(
      path, "",
      [&](const LcmLogEvent& e) {
        if (e.channel != channel) {
          ++others[e.channel];
          return;
        }
        NodePose p;
        p.event_number = e.event_number;
        p.receive_utime = e.utime;
        const Status s =
            platform::decodeChecked(std::span<const std::uint8_t>(e.data), e.data.size(), &p.msg);
        if (!s.ok()) {
          throw ToolError(path + ": event " + std::to_string(e.event_number) + " (byte " +
                          std::to_string(e.offset) + ") on '" + channel +
                          "': not a valid pose_t: " + (s.detail ? s.detail : "decode failed"));
        }
        out.push_back(p);
      },
      warning);
  if (out.empty()) {
    std::string names;
    for (const auto& [name, count] : others)
      names += (names.empty() ? "" : ", ") + name + " (" + std::to_string(count) + ")";
    throw ToolError(path + ": no event on the pose channel '" + channel + "'" +
                    (names.empty() ? std::string(": the log is empty") : "; the log holds " + names));
  }
  return out;
}

PairedPoses pairWithTruth(const std::vector<NodePose>& poses, const LoopTruth& truth, int loop_frames) {
  PairedPoses out;
  out.truth.folder = truth.file().folder;
  out.truth.header = truth.file().header;
  for (const NodePose& p : poses) {
    const int k = truth.sceneFrame(p.msg.frame_seq, loop_frames);
    if (k < 0) {
      ++out.skipped;
      continue;
    }
    TruthFrame tf = truth.frame(k);
    // Numbered by frame_seq: eval orders its frames by number, and a loop's frames must stay apart.
    tf.frame = static_cast<int>(std::min<std::int64_t>(p.msg.frame_seq, INT_MAX));
    tf.image = frameName(p.msg.frame_seq);
    out.truth.frames.push_back(std::move(tf));
    LoggedFrame f;
    f.image = frameName(p.msg.frame_seq);
    f.line = static_cast<int>(p.event_number);
    if (p.msg.status == fidpose::pose_t::STATUS_OK) {
      LoggedPose lp;
      lp.T_C_T = poseOf(p.msg);
      lp.cov = covarianceOf(p.msg);
      lp.inliers = p.msg.markers_used;
      lp.matched = p.msg.markers_used;
      lp.rms_px = p.msg.reproj_rms_px;
      lp.tone_gamma = p.msg.tone_gamma;
      lp.variance_factor = p.msg.variance_factor;
      f.target = lp;
    } else {
      f.target_error = poseStatusName(p.msg.status);
    }
    out.log.push_back(std::move(f));
    out.poses.push_back(&p);
  }
  return out;
}

std::vector<FrameResult> evaluateNodePoses(const PairedPoses& paired, int target, const MarkerMap& map,
                                           const std::string& log_path) {
  std::vector<FrameResult> results = evaluateFrames(paired.truth, target, map, paired.log, log_path);
  std::map<std::string, const fidpose::pose_t*> by_name;
  for (std::size_t i = 0; i < paired.log.size(); ++i) by_name[paired.log[i].image] = &paired.poses[i]->msg;
  for (FrameResult& r : results) {
    const auto it = by_name.find(r.image);
    if (it == by_name.end()) continue;
    const fidpose::pose_t& m = *it->second;
    r.markers_matched = m.markers_used;
    if (!r.has_estimate || m.n_points <= 0) continue;
    InfluencingParams ip;
    ip.alpha_rad = m.alpha_rad;
    ip.beta_rad = m.beta_rad;
    ip.alpha2_rad = finiteOrEmpty(m.alpha2_rad);
    ip.alpha3_rad = finiteOrEmpty(m.alpha3_rad);
    ip.long_z_m = m.long_z_m;
    ip.transv_x_m = m.transv_x_m;
    ip.dist_bar_m = m.dist_bar_m;
    ip.n_points = m.n_points;
    ip.dist_bc_m = m.dist_bc_m;
    r.influence = ip;
  }
  return results;
}

}  // namespace fidpose::tools
