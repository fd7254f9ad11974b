// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "camera/pinhole_radtan.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace fidpose {

/// A plane pose facing the camera at pixel `centre` and camera depth `z` (metres): its +z toward the
/// camera, +y up in the image, then tilted by `tilt_rad` about a random axis of the plane and turned by a
/// random angle about its normal (both drawn from `rng`).
Eigen::Isometry3d samplePlanePose(const PinholeRadtan& camera, Point2 centre, double z, double tilt_rad,
                                  Rng& rng);

/// What buildRandomMarkerScene places.
struct RandomMarkerSceneParams {
  int count = 12;  ///< markers to place
  MarkerStyle style = MarkerStyle::kCoded;
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;
  /// Ids: distinct, drawn at random from the dictionary (kCoded) or uniform in 1..kMaxDots (kDots).
  double side_m = 0.1;  ///< physical side L, metres (depth follows from the pixel size)
  /// Nominal side in pixels (the side the marker would have facing the camera at its distance), drawn
  /// log-uniformly in [side_px_min, side_px_max].
  double side_px_min = 24.0;
  double side_px_max = 200.0;
  double max_tilt_rad =
      1.0471975511965976;  ///< angle between marker normal and line of sight, uniform in [0, max]
  double quiet_zone_cells = 1.0;
  DotPolarity dot_polarity = DotPolarity::kBlackDotsOnWhite;
  double margin_px = 4.0;   ///< minimum gap between markers' quiet zones and to the border
  int max_attempts = 200;   ///< placement attempts per marker before giving up on it
  Background background{};  ///< background of the scene
};

/// Fills `scene` (cleared first; its background set from params) with up to params.count markers at random
/// but valid poses: fully visible including the quiet zone, in front of the camera, non-overlapping in the
/// image, random in-plane rotation and tilt. Deterministic by `seed`. Returns the number placed (fewer than
/// asked when the image is too crowded). Allocates only if the scene's vectors lack capacity.
int buildRandomMarkerScene(const RandomMarkerSceneParams& params, const PinholeRadtan& camera,
                           std::uint64_t seed, Scene* scene);

/// What buildClutterScene draws.
struct ClutterSceneParams {
  int shapes = 40;           ///< random polygons (squares, rectangles, triangles, convex and star shapes)
  int black_squares = 6;     ///< black squares with white polygonal blobs (irregular, non-grid, non-circular)
  int frames = 4;            ///< black square frames with an empty white interior (not markers)
  double min_size_px = 8.0;  ///< size range of the shapes, pixels
  double max_size_px = 240.0;
  double max_tilt_rad = 1.0;  ///< tilt of the shapes' planes
};

/// Fills `scene` (cleared first) with a marker-free clutter scene: a random background (uniform, gradient,
/// value noise or checkerboard) and random shapes that are not markers. Deterministic by `seed`.
/// Returns the number of polygons.
int buildClutterScene(const ClutterSceneParams& params, const PinholeRadtan& camera, std::uint64_t seed,
                      Scene* scene);

}  // namespace fidpose
