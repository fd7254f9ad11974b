// SPDX-License-Identifier: Apache-2.0
#include "tools/common/evaluation/eval_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <system_error>

#include <Eigen/Eigenvalues>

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

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// What differs between the headers of two truth files ("" when they are of the same render).
std::string headerDifferences(const TruthHeader& a, const TruthHeader& b) {
  std::string out;
  auto add = [&out](const std::string& what) { out += (out.empty() ? "" : ", ") + what; };
  if (a.scene_name != b.scene_name) add("scene '" + a.scene_name + "' vs '" + b.scene_name + "'");
  if (a.seed != b.seed) add("seed " + std::to_string(a.seed) + " vs " + std::to_string(b.seed));
  if (a.frames != b.frames) add("frames " + std::to_string(a.frames) + " vs " + std::to_string(b.frames));
  if (a.width != b.width || a.height != b.height)
    add("image size " + sizeText(a.width, a.height) + " vs " + sizeText(b.width, b.height));
  return out;
}

// The folder holding the image of `f`: its path as given (relative to the current folder), else relative
// to the log's folder; empty when neither holds the image.
std::filesystem::path findImageFolder(const LoggedFrame& f, const std::filesystem::path& log_dir) {
  const std::filesystem::path image(f.image);
  std::vector<std::filesystem::path> candidates{image};
  if (image.is_relative()) candidates.push_back(log_dir / image);
  for (const std::filesystem::path& c : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) {
      const std::filesystem::path dir = c.parent_path();
      return dir.empty() ? std::filesystem::path(".") : dir;
    }
  }
  return {};
}

std::string shortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::string covarianceProblem(const Matrix6d& cov) {
  if (!cov.allFinite()) return "not finite";
  const double scale = cov.cwiseAbs().maxCoeff();
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return "not symmetric";
  const double largest_variance = cov.diagonal().maxCoeff();
  if (largest_variance > kMaxUsableVariance)
    return "absurdly large (variance " + shortNumber(largest_variance) + ")";
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (cov + cov.transpose()), Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return "not positive definite (no eigen decomposition)";
  const Vector6d lambda = eig.eigenvalues();  // ascending
  if (!(lambda[0] > 0.0)) return "not positive definite (smallest eigenvalue " + shortNumber(lambda[0]) + ")";
  if (lambda[0] <= 1e-12 * lambda[5]) {
    return "nearly singular (eigenvalues " + shortNumber(lambda[0]) + " to " + shortNumber(lambda[5]) + ")";
  }
  return {};
}

std::vector<const FrameResult*> flaggedCovariances(const std::vector<FrameResult>& frames) {
  std::vector<const FrameResult*> out;
  for (const FrameResult& f : frames) {
    if (f.has_estimate && !f.covariance_problem.empty()) out.push_back(&f);
  }
  return out;
}

std::string flaggedCovarianceLine(const std::vector<FrameResult>& frames, std::size_t listed) {
  const std::vector<const FrameResult*> flagged = flaggedCovariances(frames);
  if (flagged.empty()) return {};
  std::string out = std::to_string(flagged.size()) +
                    " pose(s) with an unusable covariance, left out of the sigmas, NEES and coverage: ";
  for (std::size_t i = 0; i < flagged.size() && i < listed; ++i) {
    out += (i == 0 ? "" : ", ") + std::string("frame ") + std::to_string(flagged[i]->frame) + " (" +
           flagged[i]->covariance_problem + ")";
  }
  if (flagged.size() > listed) out += " and " + std::to_string(flagged.size() - listed) + " more";
  return out;
}

std::vector<std::string> checkSameSequence(const TruthFile& truth, const std::string& truth_path,
                                           const std::vector<LoggedFrame>& log, const std::string& log_path) {
  const std::string both = "'" + log_path + "' and '" + truth_path + "' are not of the same scene: ";
  const TruthHeader& h = truth.header;
  std::vector<std::string> notes;
  int unsized = 0;
  for (const LoggedFrame& f : log) {
    if (f.width == 0) {
      ++unsized;
      continue;
    }
    if (f.width != h.width || f.height != h.height) {
      throw ToolError(both + "line " + std::to_string(f.line) + "'s image '" + f.image + "' is " +
                      sizeText(f.width, f.height) + ", the frames of scene '" + h.scene_name + "' are " +
                      sizeText(h.width, h.height));
    }
  }
  if (unsized > 0) {
    notes.push_back(log_path + ": " + std::to_string(unsized) +
                    " line(s) without \"width\" and \"height\": their image size is not checked");
  }
  const std::filesystem::path truth_dir = truth.folder.empty() ? "." : truth.folder;
  const std::filesystem::path log_dir = std::filesystem::path(log_path).parent_path();
  std::set<std::string> checked;
  for (const LoggedFrame& f : log) {
    const std::string given = std::filesystem::path(f.image).parent_path().string();
    if (!checked.insert(given).second) continue;
    const std::string shown = given.empty() ? "." : given;
    const std::filesystem::path dir = findImageFolder(f, log_dir.empty() ? "." : log_dir);
    if (dir.empty()) {
      notes.push_back(log_path + ": line " + std::to_string(f.line) + "'s image '" + f.image +
                      "' is not found: its folder's scene is not checked (the image size is)");
      continue;
    }
    std::error_code ec;
    if (std::filesystem::equivalent(dir, truth_dir, ec)) continue;
    const std::filesystem::path other = dir / "truth.jsonl";
    if (!std::filesystem::exists(other, ec)) {
      notes.push_back(log_path + ": the images of line " + std::to_string(f.line) + " are in '" + shown +
                      "', not in the truth file's folder, and it holds no truth.jsonl: their scene is " +
                      "checked by the image size only");
      continue;
    }
    TruthFile theirs;
    try {
      theirs = TruthFile::load(other.string());
    } catch (const ToolError& e) {
      throw ToolError(both + "the images of line " + std::to_string(f.line) + " are in '" + shown +
                      "', another render, whose truth cannot be read: " + e.what());
    }
    const std::string differences = headerDifferences(theirs.header, h);
    if (!differences.empty()) {
      throw ToolError(
          both + "the images of line " + std::to_string(f.line) + " are in '" + shown +
          "', rendered from another scene (its truth.jsonl against the truth file: " + differences + ")");
    }
  }
  return notes;
}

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
      r.tone_gamma = f.target->tone_gamma;
      r.variance_factor = f.target->variance_factor;
      r.errors = comparePoses(r.T_true, r.T_est);
      r.influence = influence(tt, map, inlierMarkers(f, tt, map, r.inliers));
      r.covariance_problem = covarianceProblem(r.cov);
      if (r.covariance_problem.empty()) {
        r.sigmas = propagateToReportedErrors(r.T_est, r.cov);
        r.check = checkCovariance(r.errors.error, r.cov);
        r.position_sigma_m = std::sqrt(r.cov.topLeftCorner<3, 3>().trace());
        r.rotation_sigma_rad = std::sqrt(r.cov.bottomRightCorner<3, 3>().trace());
      } else {
        r.position_sigma_m = r.rotation_sigma_rad = std::numeric_limits<double>::quiet_NaN();
      }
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
    if (!f.covariance_problem.empty()) {
      // Its error counts; its covariance gives no NEES, coverage or sigma (a NaN one is left out).
      ++s.unusable_covariances;
      samples.push_back({f.errors.error, Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN())});
      continue;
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
