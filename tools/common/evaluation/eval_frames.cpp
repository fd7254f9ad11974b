// SPDX-License-Identifier: Apache-2.0
#include "tools/common/evaluation/eval_frames.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string baseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

const TruthMarker* findTruthMarker(const TruthTarget& t, const LoggedMarker& m) {
  for (const TruthMarker& tm : t.markers) {
    if (tm.id == m.id && tm.dictionary == m.dictionary) return &tm;
  }
  return nullptr;
}

int findMapMarker(const MarkerMap& map, const LoggedMarker& m) {
  if (m.dictionary == "DOTS") return map.findDots(m.id);
  const Dictionary* d = findDictionary(m.dictionary);
  return d == nullptr ? -1 : map.find(d->id, m.id);
}

// The markers the pose used: of the map markers detected, the `inliers` whose detected corners lie
// closest to their exact projections (the pipeline reports how many it used, not which; a marker it
// rejected is one whose corners are far off).
std::vector<int> inlierMarkers(const LoggedFrame& f, const TruthTarget& truth, const MarkerMap& map,
                               int inliers) {
  std::vector<std::pair<double, int>> scored;
  for (const LoggedMarker& m : f.markers) {
    if (!m.in_map) continue;
    const int index = findMapMarker(map, m);
    if (index < 0) continue;
    const TruthMarker* tm = findTruthMarker(truth, m);
    double worst = 1e9;
    if (tm != nullptr) {
      worst = 0.0;
      for (int k = 0; k < 4; ++k) {
        worst =
            std::max(worst, std::hypot(m.corners[k].x - tm->corners[k].x, m.corners[k].y - tm->corners[k].y));
      }
    }
    scored.emplace_back(worst, index);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<int> out;
  for (std::size_t i = 0; i < scored.size() && static_cast<int>(i) < inliers; ++i)
    out.push_back(scored[i].second);
  return out;
}

std::optional<InfluencingParams> influence(const TruthTarget& truth, const MarkerMap& map,
                                           const std::vector<int>& markers) {
  std::vector<InfluencePoint> points;
  for (int index : markers) {
    const auto i = static_cast<std::size_t>(index);
    appendMarkerCorners(truth.T_C_T * map.poseT(i), map.marker(i).side_m, &points);
  }
  const Eigen::Vector3d origin = truth.T_C_T.translation();
  const Eigen::Vector3d common = truth.v_C - truth.w_C.cross(origin - truth.rotation_centre_C);
  for (InfluencePoint& p : points) {
    p.v_rotation_C = tangentialVelocity(truth.w_C, truth.rotation_centre_C, p.p_C);
    p.v_translation_C = common;
  }
  if (points.empty()) return std::nullopt;
  return influencingParameters(points);
}

}  // namespace

std::vector<FrameResult> evaluateFrames(const TruthFile& truth, int target, const MarkerMap& map,
                                        const std::vector<LoggedFrame>& log, const std::string& log_path) {
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < truth.frames.size(); ++i) by_name[truth.frames[i].image] = i;
  std::map<std::string, int> seen;
  std::vector<FrameResult> results;
  for (const LoggedFrame& f : log) {
    const std::string name = baseName(f.image);
    const auto it = by_name.find(name);
    if (it == by_name.end()) {
      throw ToolError(log_path + ": line " + std::to_string(f.line) + ": image '" + name +
                      "' is not a frame of the truth file (a different sequence?)");
    }
    if (const auto s = seen.find(name); s != seen.end()) {
      throw ToolError(log_path + ": line " + std::to_string(f.line) + ": image '" + name +
                      "' appears twice (also line " + std::to_string(s->second) + ")");
    }
    seen[name] = f.line;
    const TruthFrame& tf = truth.frames[it->second];
    const TruthTarget& tt = tf.targets[static_cast<std::size_t>(target)];
    FrameResult r;
    r.frame = tf.frame;
    r.image = name;
    r.utime = tf.utime;
    r.pose_index = tt.pose_index;
    r.run = tt.run;
    r.T_true = tt.T_C_T;
    for (const TruthMarker& m : tt.markers) r.markers_visible += m.visible ? 1 : 0;
    for (const LoggedMarker& m : f.markers) r.markers_matched += m.in_map ? 1 : 0;
    if (f.target) {
      r.has_estimate = true;
      r.T_est = f.target->T_C_T;
      r.cov = f.target->cov;
      r.inliers = f.target->inliers;
      r.errors = comparePoses(r.T_true, r.T_est);
      r.sigmas = propagateToReportedErrors(r.T_est, r.cov);
      r.check = checkCovariance(r.errors.error, r.cov);
      r.influence = influence(tt, map, inlierMarkers(f, tt, map, r.inliers));
      r.position_sigma_m = std::sqrt(std::max(0.0, r.cov.topLeftCorner<3, 3>().trace()));
      r.rotation_sigma_rad = std::sqrt(std::max(0.0, r.cov.bottomRightCorner<3, 3>().trace()));
    } else {
      r.failure = f.target_error.empty() ? "no pose" : f.target_error;
    }
    results.push_back(std::move(r));
  }
  std::sort(results.begin(), results.end(),
            [](const FrameResult& a, const FrameResult& b) { return a.frame < b.frame; });
  return results;
}

SequenceSummary summarise(const std::vector<FrameResult>& frames) {
  SequenceSummary s;
  s.frames = static_cast<int>(frames.size());
  std::vector<Eigen::Vector3d> pos, rot, sig_pos, sig_rot;
  std::vector<double> pos_norm, angle;
  std::vector<ErrorSample> samples;
  for (const FrameResult& f : frames) {
    if (!f.has_estimate) continue;
    ++s.estimated;
    pos.push_back(f.errors.position_error_m * 1e3);
    rot.push_back(f.errors.euler_error_rad * kRadToDeg);
    pos_norm.push_back(f.errors.position_error_norm_m * 1e3);
    angle.push_back(f.errors.rotation_angle_rad * kRadToDeg);
    if (f.sigmas) {
      sig_pos.push_back(f.sigmas->position_m * 1e3);
      sig_rot.push_back(f.sigmas->euler_rad * kRadToDeg);
    }
    samples.push_back({f.errors.error, f.cov});
  }
  s.position_mm = perAxisStats<3>(pos);
  s.rotation_deg = perAxisStats<3>(rot);
  s.position_norm_mm = axisStats(pos_norm);
  s.rotation_angle_deg = axisStats(angle);
  s.sigma_position_mm = perAxisStats<3>(sig_pos);
  s.sigma_rotation_deg = perAxisStats<3>(sig_rot);
  s.consistency = summarizeConsistency(samples);
  return s;
}

RepeatabilityResult repeatability(const std::vector<FrameResult>& frames) {
  RepeatabilityResult out;
  std::map<int, std::vector<const FrameResult*>> by_pose;
  for (const FrameResult& f : frames) {
    if (f.has_estimate && f.pose_index >= 0) by_pose[f.pose_index].push_back(&f);
  }
  std::vector<std::vector<Vector6d>> run_means;
  bool runs_ok = !by_pose.empty();
  for (const auto& [pose, list] : by_pose) {
    std::vector<Pose> attained;
    for (const FrameResult* f : list) attained.push_back(f->T_est);
    if (auto iso = iso9283PoseCharacteristics(list.front()->T_true, attained))
      out.poses.push_back({pose, *iso});
    std::map<int, std::pair<Vector6d, int>> sums;
    for (const FrameResult* f : list) {
      Vector6d e;
      e << f->errors.position_error_m, f->errors.euler_error_rad;
      auto& [sum, n] = sums[f->run];
      if (n == 0) sum.setZero();
      sum += e;
      ++n;
    }
    if (sums.size() < 2) runs_ok = false;
    std::vector<Vector6d> means;
    for (const auto& [run, sn] : sums) means.push_back(sn.first / sn.second);
    run_means.push_back(means);
    out.run_pose_indices.push_back(pose);
  }
  if (runs_ok) out.runs = runToRunRepeatability(run_means);
  return out;
}

}  // namespace fidpose::tools
