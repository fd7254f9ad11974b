// SPDX-License-Identifier: Apache-2.0
#pragma once

// The synthetic scenes of the detector, pose and tracker tests, rendered through src/sim: the cameras,
// the standard sensor, targets facing the camera, a grid board on its plate, and a renderer with a scene
// and an image of the camera's size. One place, so that every test renders the same way.
//
//     test::RenderFixture fx;
//     REQUIRE(fx.init(test::renderCamera(640, 480, 600.0), {640, 480, 16}).ok());
//     buildRandomMarkerScene(params, fx.camera, 3, &fx.scene);
//     REQUIRE(fx.render(1).ok());                   // fx.image, fx.truth()

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "camera/camera_model.hpp"
#include "camera/pinhole_radtan.hpp"
#include "core/status.hpp"
#include "geometry/pose.hpp"
#include "image/image_buffer.hpp"
#include "map/marker_map.hpp"
#include "sim/renderer.hpp"
#include "sim/scene.hpp"
#include "sim/sensor.hpp"

namespace fidpose::test {

/// The sensor of the accuracy tests: Gaussian PSF sigma 0.6 px, noise sigma 2 grey levels.
SensorParams standardSensor();

/// A pinhole camera of `width` x `height` px with focal length `focal_px` and the principal point at the
/// image centre (PinholeRadtan::ideal), with the distortion coefficients k1, k2, p1 given (zero = none).
PinholeRadtan renderCamera(int width, int height, double focal_px, double k1 = 0.0, double k2 = 0.0,
                           double p1 = 0.0);

/// The rotation R_C_T of a planar target facing the camera (its +z towards the camera, its y down in the
/// image): turned by `spin_rad` about its normal, then tilted by `tilt_rad` about `tilt_axis` (a unit
/// vector in the target's plane).
Eigen::Matrix3d facingRotation(double spin_rad, double tilt_rad, const Eigen::Vector3d& tilt_axis);

/// The camera of the pose and tracker tests: 1280 x 960, f = 1000 px, principal point at the centre, no
/// distortion.
const CameraModel& boardCamera();

/// The board of the pose and tracker tests facing the camera: turned 0.2 rad about its normal, tilted by
/// `tilt_rad` about its y axis, its centre at (0.02, 0.01, `distance_m`) in the camera frame.
Pose boardFacingPose(double distance_m, double tilt_rad);

/// Appends the markers of `map`, placed by the target's pose T_C_T, to `scene`: dictionary, id and side
/// from the map, each with a white margin of `quiet_zone_cells` cells.
void addMapMarkers(const MarkerMap& map, const Pose& T_C_T, double quiet_zone_cells, Scene* scene);

/// Appends the white plate that carries a 3 x 4 grid board of markers of side `side_m` with gaps `gap_m`
/// (map/grid_board.hpp), placed by T_C_T; it reaches past the markers, so they need no quiet zone.
void addBoardPlate(const Pose& T_C_T, double side_m, double gap_m, Scene* scene);

/// The text of a scene file shipped in tools/sim/scenes (`name` as "mockup_rotation.yaml"); empty when it
/// cannot be read.
std::string shippedSceneText(const std::string& name);

/// A renderer for one camera, a scene to fill and an image of the camera's size to render into.
struct RenderFixture {
  PinholeRadtan camera;
  Scene scene;
  SensorParams sensor = standardSensor();
  ImageBuffer image;
  Renderer renderer;

  /// Sets the camera, allocates the image and initialises the renderer with `limits` (which must hold the
  /// camera's size).
  Status init(const PinholeRadtan& camera_in, const RendererLimits& limits = {});
  /// Renders `scene` through `camera` and `sensor` with noise seed `seed` into `out`.
  Status render(std::uint64_t seed, ImageViewMut out, const RenderParams& params = {});
  /// The same into `image`.
  Status render(std::uint64_t seed, const RenderParams& params = {}) {
    return render(seed, image.mut(), params);
  }
  /// Renders `scene` through `camera` without the sensor: the clean image and the truth, for many noise
  /// realisations by applySensor.
  Status renderClean(const RenderParams& params = {}) { return renderer.renderClean(scene, camera, params); }
  /// One realisation of `sensor` (noise seed `seed`) over the last clean render, into `out`.
  Status applySensor(std::uint64_t seed, ImageViewMut out) { return renderer.applySensor(sensor, seed, out); }
  /// The same into `image`.
  Status applySensor(std::uint64_t seed) { return applySensor(seed, image.mut()); }
  /// The ground truth of the last render.
  [[nodiscard]] const FixedVector<MarkerTruth>& truth() const { return renderer.truth(); }
};

}  // namespace fidpose::test
