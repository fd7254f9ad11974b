#pragma once

// Frame by frame: what the renderer draws for a frame of a scenario (its sub-exposures for motion blur)
// and the truth of every target in it.

#include <cstdint>
#include <vector>

#include "scenario/scene_spec.hpp"
#include "sim/scene.hpp"

namespace fidpose::scenario {

/// The truth of one target at a frame's time (the middle of its exposure).
struct TargetTruth {
  int target = -1;                ///< index in SceneSpec::targets
  Pose T_C_T = Pose::Identity();  ///< the target in the camera frame
  /// Motion in C: the target origin's velocity (m/s), angular velocity (rad/s) and the centre it turns
  /// about (sim::TrajectorySample::rotation_centre_B, in C).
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
void buildFrame(const SceneSpec& spec, int frame, std::vector<sim::Scene>* sub_scenes, FrameTruth* truth);

/// The sensor-noise seed of a frame's realisation: realisation 0 is the frame `fidpose sim` writes,
/// 1, 2, ... the Monte Carlo re-renders of `fidpose eval`; all distinct and fixed by the scene's seed.
std::uint64_t frameNoiseSeed(std::uint64_t scene_seed, int frame, int realisation);

/// The index of the sub-exposure at the frame time (the middle one).
inline int frameTimeSubExposure(const SceneSpec& spec) { return spec.camera.motion_samples / 2; }

}  // namespace fidpose::scenario
