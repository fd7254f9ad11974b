// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "camera/camera_model.hpp"

namespace fidpose {

/// Whether a camera's distortion can be inverted over its whole image, and if not why.
struct DistortionInvertibility {
  static constexpr int kTextCapacity = 224;  ///< bytes of `text`, terminating zero included

  bool ok = true;
  /// Empty when ok; else one line such as "not invertible over the image (the radial map folds at r = 0.082,
  /// distorted radius 0.054, inside the image's corner radius 0.72; k1 = -50)".
  char text[kTextCapacity] = {};
};

/// Checks that the distortion of the valid `camera` (validate() succeeds) is one-to-one over its image and
/// that undistortion converges there, so that every pixel of the image has one ray:
///  - radially, the distorted radius f(r) = r radial(r^2) (radtan, its rational part included) or
///  theta_d(theta)
///    (fisheye) increases (f' > 0, and the rational denominator stays positive) from the centre up to the
///    radius at which it reaches the normalised distorted radius of the image's farthest corner; a fold
///    before it is refused. For the fisheye the scan ends at theta = 90 degrees (corners beyond it see
///    behind the lens, which unproject() declines; not a fold);
///  - pixels sampled along the image's border (corners included) are unprojected: each must converge.
/// Allocates nothing; a few hundred evaluations of the model.
DistortionInvertibility checkDistortionInvertible(const CameraModel& camera);

}  // namespace fidpose
