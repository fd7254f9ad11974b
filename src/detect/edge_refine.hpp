// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/geometry2d.hpp"
#include "image/image_view.hpp"

namespace fidpose {

class UndistortionMap;
struct SideFrame;

/// A straight edge between a dark side and a bright side, fitted to the grey image.
/// The line is {p : n . (p - m) = 0} with n the unit normal towards the bright side; `cov` is the 2x2
/// covariance of (rotation angle of n in radians, offset along n in pixels) about the reference point m.
struct EdgeLine {
  Point2 n;
  Point2 m;
  double cov[2][2] = {{0, 0}, {0, 0}};
  double blur_sigma_px = 0.0;  ///< fitted edge spread (standard deviation of the edge profile)
  double residual_grey = 0.0;  ///< RMS residual of the fit, grey levels
  double contrast_grey = 0.0;  ///< fitted bright minus dark level, grey levels
  int pixels = 0;              ///< pixels used
  /// The offset's variance over what it would be with the other four parameters known (>= 1): how much
  /// the levels and the spread, poorly seen in a narrow band, leave the offset undetermined.
  double offset_inflation = 1.0;
  /// The cluster-robust (sandwich) variance of (angle, offset) over `cov`'s, from the fit's scores summed
  /// over stretches of the edge: above 1 when neighbouring pixels' errors are correlated (a blur after the
  /// noise, a demosaic, JPEG) or of unequal variance. 1 when there are fewer than two stretches.
  double robust_ratio[2] = {1.0, 1.0};
  int clusters = 0;  ///< stretches of the edge behind robust_ratio
  /// The same ratio from the jackknife over those stretches (each left out in turn, the fit's linearised
  /// change): not shrunk by the fitted levels absorbing part of each stretch's error. robust_ratio when it
  /// cannot be formed (fewer than two stretches, or one the rest of the side cannot do without).
  double jackknife_ratio[2] = {1.0, 1.0};
  /// The illumination's relative slope along the edge (per pixel from its middle), fitted with the rest
  /// when significant (vignetting, uneven light): both levels scaled by 1 + gain_slope t. 0 when not.
  double gain_slope = 0.0;
};

/// How the edge fit samples the image.
struct EdgeFitParams {
  double band_px = 2.0;      ///< pixels up to this distance from the initial line on either side are used
  double corner_gap_px = 3;  ///< pixels this close (along the edge) to either end are left out
  int max_columns = 48;      ///< at most this many pixel columns (or rows) along the edge
  int iterations = 8;        ///< Gauss-Newton/Levenberg-Marquardt iteration cap
  /// The other edge of the dark side, when it is within the band's reach: a marker's black border is one
  /// cell deep, and the cells beyond it are bright or dark. With inner_edge_px > 0 the model has a second
  /// step that far inside the fitted line, parallel to it and with its spread, back up to the bright level
  /// where the cell beyond is bright:
  ///     I(u, t) = dark + contrast * (Phi(u / s) + g(t) * Phi(-(u + inner_edge_px) / s)),
  /// g(t) the brightness of inner_cells (1 bright, 0 dark; the k-th cell on the k-th of inner_cell_count
  /// equal parts of a -> b) at position t along the edge, blurred along it by the spread s. The pixels
  /// beyond the cells are the caller's to keep out of the band.
  double inner_edge_px = 0.0;
  const std::uint8_t* inner_cells = nullptr;
  int inner_cell_count = 0;
  /// The bright cells' level over the bright side's, both above the dark (g is scaled by it).
  double inner_level = 1.0;
  /// The camera's tone curve undone: 256 linear intensities, one per grey level, or null to fit the grey
  /// levels as they are. A tone curve bends the blurred step asymmetrically, and the fitted line would
  /// move towards the dark side by most of a blur sigma.
  const float* tone = nullptr;
};

/// Fits a blurred step edge I = dark + contrast * Phi(u / s), u the signed distance to the line (with the
/// inner edge of EdgeFitParams when it is given; both levels scaled by 1 + kappa t along the edge when a
/// score test finds the light uneven along it), to the
/// pixels of a band around the segment a -> b (the bright side to the left of a -> b on screen, i.e. the
/// outside of a clockwise quad). Least squares over (angle, offset, dark, contrast, s); the covariance is
/// the residual variance times the inverse normal matrix. Allocation-free. False when the fit fails.
bool fitEdge(const ImageView& image, Point2 a, Point2 b, const EdgeFitParams& params, EdgeLine* line);

/// As fitEdge, with the camera's distortion taken out (detect/side_frame.hpp): the line is straight in the
/// coordinates r of `frame` (the undistorted plane, scaled to pixels at the side's middle) and the pixel
/// band follows the side's curve in the image. `a` and `b` are the side's ends in pixels; the result's
/// n, m and cov are in frame coordinates. Allocation-free.
bool fitEdgeInFrame(const ImageView& image, const UndistortionMap& map, const SideFrame& frame, Point2 a,
                    Point2 b, const EdgeFitParams& params, EdgeLine* line);

/// Warms the lookup tables of the edge model (called from init, so that no first-use work happens later).
void prepareEdgeModel();

}  // namespace fidpose
