#pragma once

// The scenes of a scenario frame built without allocating: the same plates and markers, in the same
// order and at the same poses, as scenario::buildFrame draws (scene_frames.hpp), but into storage sized
// once for the whole scene, so that a live synthetic camera renders frame after frame allocation-free.

#include <cstddef>
#include <vector>

#include "core/status.hpp"
#include "geometry/pose.hpp"
#include "scenario/scene_spec.hpp"
#include "sim/scene.hpp"
#include "sim/trajectory.hpp"

namespace fidpose::platform {

/// Builds the sub-exposure scenes of a frame of `spec` (which must outlive it) into reserved storage.
///
///     SimFrameBuilder b;
///     b.init(spec);                   // allocates
///     b.build(k);                     // never allocates
///     renderer.renderCleanExposure(b.scenes(), b.sceneCount(), ...);
class SimFrameBuilder {
 public:
  /// Reserves every list for the largest frame the scene can produce (all markers and plates facing the
  /// camera at once). kInvalidArgument for a scene without frames.
  Status init(const scenario::SceneSpec& spec);

  /// Builds the scenes of frame `frame` (0 <= frame < spec.frames); kInvalidArgument outside that range
  /// or before init.
  Status build(int frame);

  /// The sub-exposure scenes of the last build (CameraSpec::motion_samples of them, at least one).
  [[nodiscard]] const sim::Scene* scenes() const { return scenes_.data(); }
  [[nodiscard]] int sceneCount() const { return static_cast<int>(scenes_.size()); }

 private:
  const scenario::SceneSpec* spec_ = nullptr;
  std::vector<sim::Scene> scenes_;
  std::vector<sim::TrajectorySample> samples_;  ///< per target, at the frame
  std::vector<Pose> T_C_T_;                     ///< per target, at the frame time
  std::vector<std::size_t> order_;              ///< targets, farthest first
};

}  // namespace fidpose::platform
