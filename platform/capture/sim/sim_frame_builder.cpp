#include "platform/capture/sim/sim_frame_builder.hpp"

#include <algorithm>

namespace fidpose::platform {
namespace {

// A plane (z out of its printed side) faces a camera at the origin of C when the camera is on that side.
bool facesCamera(const Pose& T_C_P) { return T_C_P.linear().col(2).dot(T_C_P.translation()) < 0.0; }

sim::MarkerItem markerItem(const MapMarker& m, const scenario::TargetSpec& target, const Pose& T_C_M) {
  sim::MarkerItem item;
  item.style = m.kind == MarkerKind::kDots ? sim::MarkerStyle::kDots : sim::MarkerStyle::kCoded;
  item.dictionary = m.dictionary;
  item.id = m.id;
  item.side_m = m.side_m;
  item.T_C_M = T_C_M;
  item.quiet_zone_cells = target.marker_quiet_zone_cells;
  item.black_reflectance = target.marker_black;
  item.white_reflectance = target.marker_white;
  return item;
}

}  // namespace

Status SimFrameBuilder::init(const scenario::SceneSpec& spec) {
  if (spec.frames <= 0) return Status::failure(StatusCode::kInvalidArgument, "the scene has no frames");
  spec_ = &spec;
  std::size_t markers = 0;
  std::size_t plates = 0;
  std::size_t vertices = 0;
  for (const scenario::TargetSpec& t : spec.targets) {
    markers += t.markers.size();
    plates += t.plates.size();
    for (const scenario::Plate& p : t.plates) vertices += p.vertices_m.size();
  }
  scenes_.assign(static_cast<std::size_t>(std::max(1, spec.camera.motion_samples)), sim::Scene{});
  for (sim::Scene& s : scenes_) {
    s.markers.reserve(markers);
    s.polygons.reserve(plates);
    s.polygon_vertices.reserve(vertices);
  }
  samples_.assign(spec.targets.size(), sim::TrajectorySample{});
  T_C_T_.assign(spec.targets.size(), Pose::Identity());
  order_.assign(spec.targets.size(), 0);
  return Status::success();
}

Status SimFrameBuilder::build(int frame) {
  if (spec_ == nullptr) return Status::failure(StatusCode::kInvalidArgument, "sim frame built before init");
  if (frame < 0 || frame >= spec_->frames)
    return Status::failure(StatusCode::kInvalidArgument, "sim frame out of the scene's range");
  const scenario::SceneSpec& spec = *spec_;
  const Pose T_C_B = inversePose(spec.camera.T_B_C);
  const std::size_t n_targets = spec.targets.size();
  for (std::size_t t = 0; t < n_targets; ++t) {
    samples_[t] = scenario::targetSample(spec.targets[t], frame);
    T_C_T_[t] = T_C_B * samples_[t].T_B_T;
  }
  // Farthest target first, ties in scene order (a stable insertion sort: std::stable_sort may allocate).
  for (std::size_t t = 0; t < n_targets; ++t) {
    std::size_t k = t;
    const double d = T_C_T_[t].translation().norm();
    while (k > 0 && T_C_T_[order_[k - 1]].translation().norm() < d) {
      order_[k] = order_[k - 1];
      --k;
    }
    order_[k] = t;
  }

  const int n_sub = static_cast<int>(scenes_.size());
  const int mid = n_sub / 2;
  for (int k = 0; k < n_sub; ++k) {
    sim::Scene& scene = scenes_[static_cast<std::size_t>(k)];
    scene.clear();
    scene.background = spec.background;
    const double dt = n_sub > 1 ? spec.camera.exposure_s * ((k + 0.5) / n_sub - 0.5) : 0.0;
    for (std::size_t i_order = 0; i_order < n_targets; ++i_order) {
      const std::size_t t = order_[i_order];
      const scenario::TargetSpec& target = spec.targets[t];
      const Pose& T_C_T_mid = T_C_T_[t];
      const Pose T_C_T =
          k == mid && (n_sub % 2 == 1) ? T_C_T_mid : T_C_B * sim::poseAtOffset(samples_[t], dt);
      for (const scenario::Plate& plate : target.plates) {
        if (!facesCamera(T_C_T_mid * plate.T_T_P)) continue;
        sim::PolygonItem poly;
        poly.T_C_P = T_C_T * plate.T_T_P;
        poly.first_vertex = static_cast<int>(scene.polygon_vertices.size());
        poly.vertex_count = static_cast<int>(plate.vertices_m.size());
        poly.reflectance = plate.reflectance;
        for (const Eigen::Vector2d& v : plate.vertices_m) scene.polygon_vertices.push_back(v);
        scene.polygons.push_back(poly);
      }
      for (std::size_t i = 0; i < target.markers.size(); ++i) {
        if (!facesCamera(T_C_T_mid * target.T_T_M_actual[i])) continue;
        scene.markers.push_back(markerItem(target.markers[i], target, T_C_T * target.T_T_M_actual[i]));
      }
    }
  }
  return Status::success();
}

}  // namespace fidpose::platform
