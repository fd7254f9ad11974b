// SPDX-License-Identifier: Apache-2.0
#pragma once

// Frame by frame: what the renderer draws for a frame of a scenario (its sub-exposures for motion blur)
// and the truth of every target in it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/status.hpp"
#include "scenario/scene_spec.hpp"
#include "sim/scene.hpp"
#include "sim/trajectory.hpp"

namespace fidpose {

/// The truth of one target at a frame's time (the middle of its exposure).
struct TargetTruth {
  int target = -1;                ///< index in SceneSpec::targets
  Pose T_C_T = Pose::Identity();  ///< the target in the camera frame
  /// Motion in C: the target origin's velocity (m/s), angular velocity (rad/s) and the centre it turns
  /// about (TrajectorySample::rotation_centre_B, in C).
  Eigen::Vector3d v_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_centre_C = Eigen::Vector3d::Zero();
  int pose_index = -1;  ///< nominal pose of a pose table, -1 on a continuous motion
  int run = 0;
};

/// Where a drawn marker came from: Scene::markers[i] is marker `marker` of target `target`.
struct MarkerOwner {
  int target = -1;
  int marker = -1;
};

/// The truth of a frame: its time and each target's truth, in SceneSpec::targets order.
struct FrameTruth {
  int frame = 0;
  std::int64_t utime = 0;
  std::vector<TargetTruth> targets;
  std::vector<MarkerOwner> owners;  ///< one per Scene::markers entry, the same in every sub-exposure
};

/// Builds the scenes of a frame: one per sub-exposure (CameraSpec::motion_samples), each the same list of
/// plates and markers (those facing the camera at the frame time, farthest target first) at the poses
/// of its time within the exposure. Marker poses are the actual ones (placement error included).
/// The renderer draws every plate before every marker, so targets must not overlap in the image: a
/// nearer target's plate does not hide a farther target's markers (a box's own faces never overlap).
/// Reuses the scenes' capacity.
void buildFrame(const SceneSpec& spec, int frame, std::vector<Scene>* sub_scenes, FrameTruth* truth);

/// buildFrame's scenes, frame after frame, without allocating: storage for the largest frame the scene can
/// produce is reserved once, so that a live synthetic camera renders allocation-free. The scenes are those
/// buildFrame gives (the same code draws both).
///
///     FrameBuilder b;
///     b.init(spec);       // allocates; `spec` must outlive the builder
///     b.build(k);         // never allocates
///     renderer.renderCleanExposure(b.scenes(), b.sceneCount(), ...);
class FrameBuilder {
 public:
  /// Reserves every list for all markers and plates facing the camera at once. kInvalidArgument for a
  /// scene without frames.
  Status init(const SceneSpec& spec);

  /// Builds the scenes of frame `frame` (0 <= frame < spec.frames); kInvalidArgument outside that range or
  /// before init.
  Status build(int frame);

  /// The sub-exposure scenes of the last build (CameraSpec::motion_samples of them, at least one).
  [[nodiscard]] const Scene* scenes() const { return scenes_.data(); }
  [[nodiscard]] int sceneCount() const { return static_cast<int>(scenes_.size()); }

 private:
  const SceneSpec* spec_ = nullptr;
  std::vector<Scene> scenes_;
  std::vector<TrajectorySample> samples_;  ///< per target, at the frame
  std::vector<Pose> T_C_T_;                ///< per target, at the frame time
  std::vector<std::size_t> order_;         ///< targets, farthest first
};

/// The sensor-noise seed of a frame's realisation: realisation 0 is the frame `fidpose sim` writes,
/// 1, 2, ... the Monte Carlo re-renders of `fidpose eval`; all distinct and fixed by the scene's seed.
std::uint64_t frameNoiseSeed(std::uint64_t scene_seed, int frame, int realisation);

/// The index of the sub-exposure at the frame time (the middle one).
inline int frameTimeSubExposure(const SceneSpec& spec) { return spec.camera.motion_samples / 2; }

}  // namespace fidpose
