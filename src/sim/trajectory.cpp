// SPDX-License-Identifier: Apache-2.0
#include "sim/trajectory.hpp"

#include <cmath>
#include <numbers>

#include "geometry/rotation_conversions.hpp"
#include "geometry/so3.hpp"

namespace fidpose {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::int64_t frameUtime(int frame, double frame_rate_hz) {
  return static_cast<std::int64_t>(std::llround(1e6 * frame / frame_rate_hz));
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

Status rotationWithSlide(const RotationSlideParams& p, std::vector<TrajectorySample>* out) {
  if (!(p.frame_rate_hz > 0.0) || !std::isfinite(p.frame_rate_hz)) {
    return Status::failure(StatusCode::kInvalidArgument, "rotationWithSlide: frame rate must be positive");
  }
  if (p.frames < 0)
    return Status::failure(StatusCode::kInvalidArgument, "rotationWithSlide: negative frames");
  if (!finite(p.axis_B) || p.axis_B.norm() < 1e-12) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "rotationWithSlide: rotation axis is zero or not finite");
  }
  if (!finite(p.slide_B) || p.slide_B.norm() < 1e-12) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "rotationWithSlide: slide direction is zero or not finite");
  }
  if (!finite(p.pivot_B) || !std::isfinite(p.rate_rad_s) || !std::isfinite(p.speed_m_s) ||
      !p.T_B_T0.matrix().allFinite()) {
    return Status::failure(StatusCode::kInvalidArgument, "rotationWithSlide: a value is not finite");
  }
  const Eigen::Vector3d axis = p.axis_B.normalized();
  const Eigen::Vector3d slide = p.slide_B.normalized();
  const Eigen::Vector3d w = p.rate_rad_s * axis;
  const Eigen::Vector3d arm0 = p.T_B_T0.translation() - p.pivot_B;
  std::vector<TrajectorySample> samples(static_cast<std::size_t>(p.frames));
  for (int k = 0; k < p.frames; ++k) {
    const double t = k / p.frame_rate_hz;
    const Eigen::Matrix3d R = expSO3(w * t);
    const Eigen::Vector3d arm = R * arm0;
    TrajectorySample& s = samples[static_cast<std::size_t>(k)];
    s.utime = frameUtime(k, p.frame_rate_hz);
    s.T_B_T = makePose(R * p.T_B_T0.linear(), p.pivot_B + p.speed_m_s * t * slide + arm);
    s.v_B = p.speed_m_s * slide + w.cross(arm);
    s.w_B = w;
    s.rotation_centre_B = p.pivot_B + p.speed_m_s * t * slide;
  }
  *out = std::move(samples);
  return Status::success();
}

Pose poseFromXyzMmAlphaBetaGammaDeg(double x_mm, double y_mm, double z_mm, double alpha_deg, double beta_deg,
                                    double gamma_deg) {
  EulerZyx angles;
  angles.roll_x = alpha_deg * kDegToRad;
  angles.pitch_y = beta_deg * kDegToRad;
  angles.yaw_z = gamma_deg * kDegToRad;
  return makePose(rotationFromEulerZyx(angles), 1e-3 * Eigen::Vector3d(x_mm, y_mm, z_mm));
}

std::vector<Pose> stewartPaperPoses() {
  // Table 2: x, y, z (mm), alpha, beta, gamma (degrees).
  constexpr double kTable[13][6] = {
      {-120, 120, 1235, 0, 0, 0}, {-120, -120, 1235, 0, 0, 0}, {0, 0, 1175, 0, 0, 0},
      {120, 120, 1115, 0, 0, 0},  {120, -120, 1115, 0, 0, 0},  {0, 0, 1175, -5, 0, 0},
      {0, 0, 1175, 5, 0, 0},      {0, 0, 1175, 0, -5, 0},      {0, 0, 1175, 0, 5, 0},
      {0, 0, 1175, 0, 0, -5},     {0, 0, 1175, 0, 0, 5},       {0, 0, 1175, -5, -5, -5},
      {0, 0, 1175, 5, 5, 5},
  };
  std::vector<Pose> poses;
  poses.reserve(13);
  for (const auto& r : kTable)
    poses.push_back(poseFromXyzMmAlphaBetaGammaDeg(r[0], r[1], r[2], r[3], r[4], r[5]));
  return poses;
}

std::vector<Pose> iso9283Poses(const Eigen::Vector3d& centre_B, const Eigen::Vector3d& size,
                               const Eigen::Matrix3d& R_B_box, const Eigen::Matrix3d& R_B_T) {
  // Corners of the measuring plane, in half-sizes of the box.
  constexpr double kCorners[4][3] = {{-1, 1, 1}, {-1, -1, 1}, {1, 1, -1}, {1, -1, -1}};
  std::vector<Pose> poses;
  poses.reserve(5);
  poses.push_back(makePose(R_B_T, centre_B));
  for (const auto& c : kCorners) {
    const Eigen::Vector3d corner_box = 0.5 * Eigen::Vector3d(c[0], c[1], c[2]).cwiseProduct(size);
    // A tenth of the diagonal from the corner: the corner is half a diagonal from the centre.
    poses.push_back(makePose(R_B_T, centre_B + 0.8 * (R_B_box * corner_box)));
  }
  return poses;
}

Status poseTableTrajectory(const std::vector<Pose>& poses, int frames_per_pose, double frame_rate_hz,
                           std::vector<TrajectorySample>* out) {
  if (poses.empty()) return Status::failure(StatusCode::kInvalidArgument, "poseTableTrajectory: no poses");
  if (frames_per_pose < 1) {
    return Status::failure(StatusCode::kInvalidArgument, "poseTableTrajectory: frames per pose must be >= 1");
  }
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) {
    return Status::failure(StatusCode::kInvalidArgument, "poseTableTrajectory: frame rate must be positive");
  }
  std::vector<TrajectorySample> samples;
  samples.reserve(poses.size() * static_cast<std::size_t>(frames_per_pose));
  int frame = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (int k = 0; k < frames_per_pose; ++k, ++frame) {
      TrajectorySample s;
      s.utime = frameUtime(frame, frame_rate_hz);
      s.T_B_T = poses[i];
      s.pose_index = static_cast<int>(i);
      s.rotation_centre_B = poses[i].translation();
      samples.push_back(s);
    }
  }
  *out = std::move(samples);
  return Status::success();
}

Pose poseAtOffset(const TrajectorySample& s, double dt_s) {
  const Eigen::Vector3d origin = s.T_B_T.translation();
  const Eigen::Vector3d common = s.v_B - s.w_B.cross(origin - s.rotation_centre_B);
  const Eigen::Matrix3d dR = expSO3(s.w_B * dt_s);
  return makePose(dR * s.T_B_T.linear(),
                  s.rotation_centre_B + common * dt_s + dR * (origin - s.rotation_centre_B));
}

Status repeatRuns(const std::vector<TrajectorySample>& once, int runs, double gap_s, double frame_rate_hz,
                  std::vector<TrajectorySample>* out) {
  if (once.empty()) return Status::failure(StatusCode::kInvalidArgument, "repeatRuns: empty trajectory");
  if (runs < 1) return Status::failure(StatusCode::kInvalidArgument, "repeatRuns: runs must be >= 1");
  if (!(gap_s >= 0.0) || !std::isfinite(gap_s)) {
    return Status::failure(StatusCode::kInvalidArgument, "repeatRuns: gap must be >= 0");
  }
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) {
    return Status::failure(StatusCode::kInvalidArgument, "repeatRuns: frame rate must be positive");
  }
  const std::int64_t period = once.back().utime - once.front().utime +
                              static_cast<std::int64_t>(std::llround(1e6 / frame_rate_hz)) +
                              static_cast<std::int64_t>(std::llround(1e6 * gap_s));
  std::vector<TrajectorySample> samples;
  samples.reserve(once.size() * static_cast<std::size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    for (const TrajectorySample& s : once) {
      TrajectorySample copy = s;
      copy.utime = s.utime - once.front().utime + r * period;
      copy.run = r;
      samples.push_back(copy);
    }
  }
  *out = std::move(samples);
  return Status::success();
}

}  // namespace fidpose
