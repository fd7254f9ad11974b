// SPDX-License-Identifier: Apache-2.0
#include "tools/monitor/monitor_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geometry/rotation_conversions.hpp"
#include "metrology/pose_errors.hpp"

namespace fidpose::tools {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

const char* captureStateName(std::int8_t s) {
  switch (s) {
    case fidpose::health_t::CAPTURE_STOPPED: return "STOPPED";
    case fidpose::health_t::CAPTURE_STARTING: return "STARTING";
    case fidpose::health_t::CAPTURE_STREAMING: return "STREAMING";
    case fidpose::health_t::CAPTURE_STALLED: return "STALLED";
    case fidpose::health_t::CAPTURE_FAILED: return "FAILED";
    default: return "UNKNOWN";
  }
}

bool hasPose(const fidpose::pose_t& m) {
  return m.status == fidpose::pose_t::STATUS_OK || m.status == fidpose::pose_t::STATUS_PREDICTED;
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

double nearestRankQuantile(std::vector<double>* values, double q) {
  if (values->empty()) return NAN;
  std::sort(values->begin(), values->end());
  const double rank = std::ceil(q * static_cast<double>(values->size()));
  const auto index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values->size()))) - 1;
  return (*values)[index];
}

std::string poseLine(const fidpose::pose_t& m) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "pose  frame %-7lld %-14s", static_cast<long long>(m.frame_seq),
                        poseStatusName(m.status));
  const auto room = [&]() { return sizeof buf - static_cast<std::size_t>(std::min<int>(n, sizeof buf - 1)); };
  if (hasPose(m)) {
    const Pose T = poseOf(m);
    const EulerZyx e = eulerZyxFromRotation(T.linear());
    const Eigen::Vector3d t_mm = 1000.0 * T.translation();
    n += std::snprintf(buf + n, room(), " xyz %8.1f %8.1f %8.1f mm  rpy %8.2f %7.2f %8.2f deg", t_mm.x(),
                       t_mm.y(), t_mm.z(), e.roll_x * kRadToDeg, e.pitch_y * kRadToDeg, e.yaw_z * kRadToDeg);
    if (const auto s = propagateToReportedErrors(T, covarianceOf(m))) {
      n += std::snprintf(buf + n, room(), "  sigma %.2f %.2f %.2f mm %.3f %.3f %.3f deg",
                         1000.0 * s->position_m.x(), 1000.0 * s->position_m.y(), 1000.0 * s->position_m.z(),
                         s->euler_rad.x() * kRadToDeg, s->euler_rad.y() * kRadToDeg,
                         s->euler_rad.z() * kRadToDeg);
    } else {
      n += std::snprintf(buf + n, room(), "  sigma n/a");
    }
  }
  std::snprintf(buf + n, room(), "  markers %d  latency %.1f ms", m.markers_used, m.latency_us / 1000.0);
  return buf;
}

std::string healthLine(const fidpose::health_t& h) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "health  %s  fps %.1f  frames captured %lld processed %lld dropped %lld  poses ok %lld  "
                "latency p50 %s p99 %s ms  map v%d (%d markers, uploads %d accepted %d refused)  "
                "overflows %lld  publish failures %lld",
                captureStateName(h.capture_state), static_cast<double>(h.fps),
                static_cast<long long>(h.frames_captured), static_cast<long long>(h.frames_processed),
                static_cast<long long>(h.frames_dropped), static_cast<long long>(h.poses_ok),
                h.latency_p50_us < 0 ? "n/a" : fixed(h.latency_p50_us / 1000.0, 1).c_str(),
                h.latency_p99_us < 0 ? "n/a" : fixed(h.latency_p99_us / 1000.0, 1).c_str(), h.map_version,
                h.map_markers, h.map_uploads_accepted, h.map_uploads_rejected,
                static_cast<long long>(h.capacity_overflows + h.markers_dropped),
                static_cast<long long>(h.publish_failures));
  return buf;
}

MonitorSession::MonitorSession(const LoopTruth* truth, int target, MonitorOptions options)
    : truth_(truth), target_(target), options_(options) {}

std::string MonitorSession::onPose(const fidpose::pose_t& msg, std::int64_t now_us) {
  if (!poses_.empty() && msg.frame_seq > poses_.back().msg.frame_seq + 1) {
    frame_gaps_ += msg.frame_seq - poses_.back().msg.frame_seq - 1;
  }
  NodePose p;
  p.receive_utime = now_us;
  p.msg = msg;
  poses_.push_back(p);
  if (options_.quiet) return "";
  const bool status_changed = msg.status != last_status_;
  last_status_ = msg.status;
  if (options_.max_pose_lines_per_s > 0 && printed_any_ && !status_changed &&
      static_cast<double>(now_us - last_line_us_) < 1e6 / options_.max_pose_lines_per_s) {
    ++suppressed_;
    return "";
  }
  printed_any_ = true;
  last_line_us_ = now_us;
  std::string line = poseLine(msg);
  if (truth_ != nullptr && msg.status == fidpose::pose_t::STATUS_OK) {
    const int k = truth_->sceneFrame(msg.frame_seq, options_.loop_frames);
    if (k >= 0) {
      const Pose& T_true = truth_->frame(k).targets[static_cast<std::size_t>(target_)].T_C_T;
      const PoseErrors e = comparePoses(T_true, poseOf(msg));
      line += "  error " + fixed(1000.0 * e.position_error_norm_m, 2) + " mm " +
              fixed(e.rotation_angle_rad * kRadToDeg, 3) + " deg (scene frame " + std::to_string(k) + ")";
    }
  }
  return line;
}

std::string MonitorSession::onHealth(const fidpose::health_t& msg) {
  ++health_count_;
  return options_.quiet ? "" : healthLine(msg);
}

std::string MonitorSession::onRefused(const std::string& channel, const std::string& why) {
  const int count = ++refused_[channel];
  if (options_.quiet && count > 1) return "";
  return "refused a message on " + channel + ": " + why;
}

std::string MonitorSession::summary() const {
  std::ostringstream out;
  out << "fidpose monitor: " << poses_.size() << " poses, " << health_count_ << " health messages";
  if (!poses_.empty()) {
    out << ", frames " << poses_.front().msg.frame_seq << ".." << poses_.back().msg.frame_seq << " ("
        << frame_gaps_ << " missing)";
  }
  out << "\n";
  for (const auto& [channel, count] : refused_)
    out << "refused: " << count << " message(s) on " << channel << "\n";
  if (poses_.empty()) return out.str();
  std::map<std::string, int> by_status;
  std::vector<double> latency_ms;
  for (const NodePose& p : poses_) {
    ++by_status[poseStatusName(p.msg.status)];
    if (p.msg.latency_us >= 0) latency_ms.push_back(p.msg.latency_us / 1000.0);
  }
  out << "status:";
  for (const auto& [name, count] : by_status) out << " " << name << " " << count;
  out << "\n";
  const double p50 = nearestRankQuantile(&latency_ms, 0.50);
  const double p99 = nearestRankQuantile(&latency_ms, 0.99);
  out << "latency [ms]: p50 " << fixed(p50, 2) << "  p99 " << fixed(p99, 2) << "\n";
  if (truth_ == nullptr) return out.str();

  const PairedPoses paired = pairWithTruth(poses_, *truth_, options_.loop_frames);
  MarkerMap no_map;  // the influencing parameters are not summarised here, so no map is needed
  (void)no_map.init(1);
  const std::vector<FrameResult> frames = evaluateNodePoses(paired, target_, no_map, "live poses");
  const SequenceSummary s = summarise(frames);
  out << "accuracy against the scene '" << truth_->file().header.scene_name << "' (" << s.estimated
      << " OK poses of " << s.frames << " with truth";
  if (paired.skipped > 0) out << ", " << paired.skipped << " past the truth";
  out << "):\n";
  const auto rms = [](const std::optional<AxisStats>& a, int decimals) {
    return a ? fixed(a->rms, decimals) : std::string("n/a");
  };
  out << "  RMS position error [mm]:  x " << rms(s.position_mm[0], 3) << "  y " << rms(s.position_mm[1], 3)
      << "  z " << rms(s.position_mm[2], 3) << "\n";
  out << "  RMS rotation error [deg]: roll " << rms(s.rotation_deg[0], 4) << "  pitch "
      << rms(s.rotation_deg[1], 4) << "  yaw " << rms(s.rotation_deg[2], 4) << "  (total angle "
      << rms(s.rotation_angle_deg, 4) << ")\n";
  if (s.consistency && s.consistency->nees_count > 0 && std::isfinite(s.consistency->mean_nees)) {
    out << "  mean NEES " << fixed(s.consistency->mean_nees, 2)
        << " (6 when honest), inside the 95 % ellipsoid "
        << fixed(100.0 * s.consistency->fraction_inside_95, 1) << " % of " << s.consistency->nees_count
        << " poses\n";
  } else {
    out << "  NEES: n/a (fewer than two OK poses with a usable covariance)\n";
  }
  return out.str();
}

}  // namespace fidpose::tools
