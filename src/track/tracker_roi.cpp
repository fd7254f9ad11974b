// SPDX-License-Identifier: Apache-2.0
// The region of interest of the next frame, and the Tracker's forwarding to its implementation.
#include <algorithm>
#include <cmath>

#include "track/tracker.hpp"
#include "track/tracker_impl.hpp"

namespace fidpose {
namespace {

// A box over more than this fraction of the image is no saving: the whole frame is searched.
constexpr double kMaxRoiFraction = 0.5;

}  // namespace

bool TrackerImpl::predictRoi(std::int64_t t_us, PixelRect* roi) const {
  if (!initialised_ || roi == nullptr || !config_.roi_search || status_ == TrackStatus::kLost ||
      beyondCoast(t_us))
    return false;
  TrackState x;
  Mat12 P;
  if (!predict(t_us, &x, &P)) return false;
  const Eigen::Matrix<double, 6, 6> P_pose = P.topLeftCorner<6, 6>();
  const Pose& T = x.T_C_T;
  const double width = camera_->width();
  const double height = camera_->height();
  double x_min = width, x_max = -1.0, y_min = height, y_max = -1.0;
  double var_x = 0.0, var_y = 0.0;
  bool any = false;
  for (std::size_t m = 0; m < map_->size(); ++m) {
    // Only markers facing the camera: their normal points against the line of sight.
    const Pose T_C_M = T * map_->poseT(m);
    if (T_C_M.linear().col(2).dot(T_C_M.translation()) >= 0.0) continue;
    const std::array<Eigen::Vector3d, 4>& corners_T = map_->cornersT(m);
    Eigen::Vector2d px[4];
    Eigen::Matrix<double, 2, 6> J[4];
    bool projected = true;
    bool inside = false;
    for (int c = 0; c < 4 && projected; ++c) {
      const Eigen::Vector3d Rp = T.linear() * corners_T[static_cast<std::size_t>(c)];
      Eigen::Matrix<double, 2, 3> J_p;
      projected = camera_->project(Rp + T.translation(), &px[c], &J_p);
      if (!projected) break;
      J[c].leftCols<3>() = J_p;
      J[c].block<1, 3>(0, 3) = Rp.cross(J_p.row(0).transpose()).transpose();
      J[c].block<1, 3>(1, 3) = Rp.cross(J_p.row(1).transpose()).transpose();
      inside = inside || (px[c].x() >= 0.0 && px[c].x() <= width - 1.0 && px[c].y() >= 0.0 &&
                          px[c].y() <= height - 1.0);
    }
    if (!projected || !inside) continue;
    any = true;
    for (int c = 0; c < 4; ++c) {
      x_min = std::min(x_min, px[c].x());
      x_max = std::max(x_max, px[c].x());
      y_min = std::min(y_min, px[c].y());
      y_max = std::max(y_max, px[c].y());
      const Eigen::Matrix2d cov = J[c] * P_pose * J[c].transpose();
      var_x = std::max(var_x, cov(0, 0));
      var_y = std::max(var_y, cov(1, 1));
    }
  }
  if (!any) return false;
  const double grow_x = config_.roi_margin_px + 3.0 * std::sqrt(var_x);
  const double grow_y = config_.roi_margin_px + 3.0 * std::sqrt(var_y);
  if (!std::isfinite(grow_x) || !std::isfinite(grow_y)) return false;
  const double x0 = std::max(0.0, std::floor(x_min - grow_x));
  const double y0 = std::max(0.0, std::floor(y_min - grow_y));
  const double x1 = std::min(width, std::ceil(x_max + grow_x) + 1.0);
  const double y1 = std::min(height, std::ceil(y_max + grow_y) + 1.0);
  if (x1 <= x0 || y1 <= y0) return false;
  if ((x1 - x0) * (y1 - y0) > kMaxRoiFraction * width * height) return false;
  roi->x0 = static_cast<int>(x0);
  roi->y0 = static_cast<int>(y0);
  roi->width = static_cast<int>(x1 - x0);
  roi->height = static_cast<int>(y1 - y0);
  return true;
}

Tracker::Tracker() : impl_(new TrackerImpl) {}
Tracker::~Tracker() = default;

Status Tracker::init(const TrackerConfig& config, const CameraModel& camera, const MarkerMap& map) {
  return impl_->init(config, camera, map);
}

bool Tracker::predictRoi(std::int64_t t_us, PixelRect* roi) const { return impl_->predictRoi(t_us, roi); }

Status Tracker::update(std::int64_t t_us, const MarkerDetection* detections, int count, bool full_frame,
                       TrackOutput* out) {
  return impl_->update(t_us, detections, count, full_frame, out);
}

Status Tracker::setMap(const MarkerMap& map) {
  impl_->setMap(map);
  return Status::success();
}

void Tracker::reset() { impl_->reset(); }
TrackStatus Tracker::status() const { return impl_->status(); }
std::uint64_t Tracker::markersDropped() const { return impl_->markersDropped(); }

}  // namespace fidpose
