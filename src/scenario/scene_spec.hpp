// SPDX-License-Identifier: Apache-2.0
#pragma once

// A bench scenario: the camera, its sensor and lens, the targets with their markers, the errors the
// pipeline does not know about, and the trajectories; everything `fidpose sim` renders and `fidpose eval`
// re-renders. Read from a scene file (scene_file.hpp, format in scene_format.md) and resolved into
// explicit marker lists and per-frame poses (targets.hpp). Host or init-time use: it allocates.

#include <cstdint>
#include <string>
#include <vector>

#include "camera/pinhole_radtan.hpp"
#include "dict/dictionary.hpp"
#include "geometry/pose.hpp"
#include "map/marker_map.hpp"
#include "sim/scene.hpp"
#include "sim/sensor.hpp"
#include "sim/trajectory.hpp"

namespace fidpose {

/// The camera that renders the frames, and the one the pipeline is told about.
struct CameraSpec {
  PinholeRadtan camera;           ///< the true camera: intrinsics, radial-tangential distortion, resolution
  PinholeRadtan pipeline_camera;  ///< the calibration the pipeline uses: `camera` plus calibration_error
  double frame_rate_hz = 30.0;    ///< frame times are k / frame_rate_hz
  /// Exposure time, seconds, centred on the frame time. With motion_samples > 1 the frame is the mean of
  /// that many renders spread evenly over the exposure (motion blur from the trajectory's velocity).
  double exposure_s = 0.0;
  int motion_samples = 1;  ///< sub-exposures per frame (odd, so that the middle one is the frame time)
  int supersample = 1;     ///< the renderer's supersampling factor (RenderParams::supersample)
  SensorParams sensor;
  Pose T_B_C = Pose::Identity();  ///< the camera in the bench frame B
};

/// The plain surface that markers are printed on (a board, a face of a box, a platform's top): a convex
/// polygon in its own plane frame P (z out of the printed side), seen only from its printed side.
struct Plate {
  Pose T_T_P = Pose::Identity();
  std::vector<Eigen::Vector2d> vertices_m;  ///< (x, y) in P, metres, in order
  double reflectance = 0.9;
};

/// What a target is, in a scene file.
enum class TargetKind : std::uint8_t {
  kBoard,       ///< a planar grid of markers on a plate
  kBox,         ///< a satellite mock-up: a box with marker grids on some of its faces
  kStewartTop,  ///< a Stewart platform's top: a hexagonal plate with three markers
  kMarkers,     ///< markers listed one by one (and optional plates)
};

/// One target of a scene, resolved: its markers (the nominal map the pipeline is given), where they really
/// are (placement error), the surfaces they sit on and the trajectory.
struct TargetSpec {
  std::string name;  ///< unique in the scene; names the map file and the truth entries
  TargetKind kind = TargetKind::kBoard;
  std::vector<MapMarker> markers;  ///< nominal marker poses T_T_M: the map the pipeline uses
  /// Where each marker really is, T_T_M, in `markers` order: the nominal pose moved by the placement error.
  std::vector<Pose> T_T_M_actual;
  std::vector<Plate> plates;
  double marker_black = 0.03;  ///< reflectance of the markers' black parts
  double marker_white = 0.92;  ///< reflectance of their white parts
  /// White margin drawn around each marker, in cells: 0 when plates carry the markers (their grid gaps
  /// stay the plate's), 1 for markers listed one by one.
  double marker_quiet_zone_cells = 0.0;
  /// Placement error of the markers on the target (standard deviations; drawn once per scene seed): the
  /// position of each marker in its own plane and along its normal, metres, and its rotation about each of
  /// its axes, radians.
  double placement_sigma_m = 0.0;
  double placement_sigma_rad = 0.0;
  std::vector<TrajectorySample> trajectory;  ///< T_B_T per frame (one sample: the target stands still)
};

/// A whole scene, resolved.
struct SceneSpec {
  std::string name;
  std::uint64_t seed = 1;  ///< drives every random choice: noise, placement errors
  CameraSpec camera;
  Background background;
  std::vector<TargetSpec> targets;
  int frames = 0;  ///< the longest trajectory; shorter ones hold their last pose
};

/// The trajectory sample of `target` at frame `frame` (the last one beyond the trajectory's end, with
/// its velocities zeroed there).
TrajectorySample targetSample(const TargetSpec& target, int frame);

}  // namespace fidpose
