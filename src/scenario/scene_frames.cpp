// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_frames.hpp"

#include <algorithm>

#include "sim/rng.hpp"

namespace fidpose {
namespace {

// A plane (z out of its printed side, origin on it) faces a camera at the origin of C when the camera
// lies on the printed side.
bool facesCamera(const Pose& T_C_P) {
  const Eigen::Vector3d n = T_C_P.linear().col(2);
  return n.dot(T_C_P.translation()) < 0.0;
}

MarkerItem markerItem(const MapMarker& m, const TargetSpec& target, const Pose& T_C_M) {
  MarkerItem item;
  item.style = m.kind == MarkerKind::kDots ? MarkerStyle::kDots : MarkerStyle::kCoded;
  item.dictionary = m.dictionary;
  item.id = m.id;
  item.side_m = m.side_m;
  item.T_C_M = T_C_M;
  item.quiet_zone_cells = target.marker_quiet_zone_cells;
  item.black_reflectance = target.marker_black;
  item.white_reflectance = target.marker_white;
  return item;
}

// The targets in drawing order, farthest from the camera first, ties in scene order: a stable insertion
// sort (std::stable_sort may allocate), into order[0..n).
void drawingOrder(const Pose* T_C_T, std::size_t n, std::size_t* order) {
  for (std::size_t t = 0; t < n; ++t) {
    std::size_t k = t;
    const double d = T_C_T[t].translation().norm();
    while (k > 0 && T_C_T[order[k - 1]].translation().norm() < d) {
      order[k] = order[k - 1];
      --k;
    }
    order[k] = t;
  }
}

// Fills the sub-exposure scenes of a frame from each target's trajectory sample and pose at the frame
// time (T_C_T_frame), in drawing order (a nearer target drawn over a farther one); appends the owner of every
// marker drawn when `owners` is not null. Allocates only when a list outgrows its capacity.
void drawScenes(const SceneSpec& spec, const TrajectorySample* samples, const Pose* T_C_T_frame,
                const std::size_t* order, Scene* scenes, int n_sub, std::vector<MarkerOwner>* owners) {
  const Pose T_C_B = inversePose(spec.camera.T_B_C);
  const int mid = n_sub / 2;
  for (int k = 0; k < n_sub; ++k) {
    Scene& scene = scenes[k];
    scene.clear();
    scene.background = spec.background;
    const double dt = n_sub > 1 ? spec.camera.exposure_s * ((k + 0.5) / n_sub - 0.5) : 0.0;
    for (std::size_t i_order = 0; i_order < spec.targets.size(); ++i_order) {
      const std::size_t t = order[i_order];
      const TargetSpec& target = spec.targets[t];
      const Pose& T_C_T_mid = T_C_T_frame[t];
      const Pose T_C_T = k == mid && (n_sub % 2 == 1) ? T_C_T_mid : T_C_B * poseAtOffset(samples[t], dt);
      for (const Plate& plate : target.plates) {
        if (!facesCamera(T_C_T_mid * plate.T_T_P)) continue;
        PolygonItem poly;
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
        if (k == 0 && owners != nullptr) owners->push_back({static_cast<int>(t), static_cast<int>(i)});
      }
    }
  }
}

}  // namespace

std::uint64_t frameNoiseSeed(std::uint64_t scene_seed, int frame, int realisation) {
  return mix64(mix64(scene_seed ^ 0x6e015e5eedULL) + (static_cast<std::uint64_t>(frame) << 24) +
               static_cast<std::uint64_t>(realisation));
}

void buildFrame(const SceneSpec& spec, int frame, std::vector<Scene>* sub_scenes, FrameTruth* truth) {
  const int n_sub = std::max(1, spec.camera.motion_samples);
  sub_scenes->resize(static_cast<std::size_t>(n_sub));
  const Pose T_C_B = inversePose(spec.camera.T_B_C);
  const Eigen::Matrix3d& R_C_B = T_C_B.linear();

  truth->frame = frame;
  truth->utime = 0;
  truth->targets.clear();
  truth->owners.clear();
  std::vector<TrajectorySample> samples;
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const TrajectorySample s = targetSample(spec.targets[t], frame);
    samples.push_back(s);
    TargetTruth tt;
    tt.target = static_cast<int>(t);
    tt.T_C_T = T_C_B * s.T_B_T;
    tt.v_C = R_C_B * s.v_B;
    tt.w_C = R_C_B * s.w_B;
    tt.rotation_centre_C = T_C_B * s.rotation_centre_B;
    tt.pose_index = s.pose_index;
    tt.run = s.run;
    truth->targets.push_back(tt);
  }
  // The frame clock: the time of the first trajectory that reaches this frame.
  for (const TargetSpec& target : spec.targets) {
    if (static_cast<int>(target.trajectory.size()) > frame) {
      truth->utime = target.trajectory[static_cast<std::size_t>(frame)].utime;
      break;
    }
  }

  std::vector<Pose> T_C_T(spec.targets.size());
  for (std::size_t t = 0; t < spec.targets.size(); ++t) T_C_T[t] = truth->targets[t].T_C_T;
  std::vector<std::size_t> order(spec.targets.size());
  drawingOrder(T_C_T.data(), T_C_T.size(), order.data());
  drawScenes(spec, samples.data(), T_C_T.data(), order.data(), sub_scenes->data(), n_sub, &truth->owners);
}

Status FrameBuilder::init(const SceneSpec& spec) {
  if (spec.frames <= 0) return Status::failure(StatusCode::kInvalidArgument, "the scene has no frames");
  spec_ = &spec;
  std::size_t markers = 0;
  std::size_t plates = 0;
  std::size_t vertices = 0;
  for (const TargetSpec& t : spec.targets) {
    markers += t.markers.size();
    plates += t.plates.size();
    for (const Plate& p : t.plates) vertices += p.vertices_m.size();
  }
  scenes_.assign(static_cast<std::size_t>(std::max(1, spec.camera.motion_samples)), Scene{});
  for (Scene& s : scenes_) {
    s.markers.reserve(markers);
    s.polygons.reserve(plates);
    s.polygon_vertices.reserve(vertices);
  }
  samples_.assign(spec.targets.size(), TrajectorySample{});
  T_C_T_.assign(spec.targets.size(), Pose::Identity());
  order_.assign(spec.targets.size(), 0);
  return Status::success();
}

Status FrameBuilder::build(int frame) {
  if (spec_ == nullptr) return Status::failure(StatusCode::kInvalidArgument, "scene frame built before init");
  if (frame < 0 || frame >= spec_->frames)
    return Status::failure(StatusCode::kInvalidArgument, "frame out of the scene's range");
  const Pose T_C_B = inversePose(spec_->camera.T_B_C);
  for (std::size_t t = 0; t < spec_->targets.size(); ++t) {
    samples_[t] = targetSample(spec_->targets[t], frame);
    T_C_T_[t] = T_C_B * samples_[t].T_B_T;
  }
  drawingOrder(T_C_T_.data(), T_C_T_.size(), order_.data());
  drawScenes(*spec_, samples_.data(), T_C_T_.data(), order_.data(), scenes_.data(), sceneCount(), nullptr);
  return Status::success();
}

}  // namespace fidpose
