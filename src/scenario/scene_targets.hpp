// SPDX-License-Identifier: Apache-2.0
#pragma once

// The target models of a scenario: grids of markers on plates, a satellite mock-up box, a Stewart
// platform's top, and the placement error that moves markers away from where the map says they are.

#include <string>

#include "scenario/scene_spec.hpp"

namespace fidpose {

/// A rows x cols grid of markers of side `side_m` with `gap_m` between neighbouring black squares,
/// centred on its plate, ids first_id + r * cols + c from the top-left (as grid_board.hpp): dictionary
/// markers, or dot markers whose dot counts are the ids (first_id >= 1, at most kMaxDots in all).
struct GridLayout {
  int rows = 1;
  int cols = 1;
  double side_m = 0.1;
  double gap_m = 0.02;
  MarkerStyle style = MarkerStyle::kCoded;
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;
  int first_id = 0;
  /// White border of the plate beyond the grid's outer black squares, metres (at least one cell).
  double margin_m = 0.02;
};

/// Adds the markers of `grid` on the plane P (T_T_P: its frame in T, z out of the printed side) to
/// `target`, and the plate under them: a rectangle around the grid with the grid's margin, or the given
/// half sizes when positive. False, with `error`, when a marker id is out of range or taken, or the grid
/// does not fit the given plate.
bool addGrid(const GridLayout& grid, const Pose& T_T_P, double plate_half_w_m, double plate_half_h_m,
             double plate_reflectance, TargetSpec* target, std::string* error);

/// A face of a box, by its outward normal in the box frame.
enum class BoxFace : std::uint8_t { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

/// The frame of a face of a box with edges `size_m` (along T's axes, T at the box's centre): origin at
/// the face's centre, z along the outward normal, y toward +z of T for the four side faces and toward +y
/// of T for the top (+z) and bottom (-z) faces; and the face's half extents along its x and y.
Pose boxFaceFrame(BoxFace face, const Eigen::Vector3d& size_m, double* half_w_m, double* half_h_m);

/// The face of a name "+x", "-x", "+y", "-y", "+z", "-z"; false for another name.
bool boxFaceFromName(const std::string& name, BoxFace* face);

/// The Stewart-platform top: a regular hexagon of circumradius `plate_radius_m` in the plane z = 0 of T
/// (the platform frame, z up out of the top), with three markers of side `side_m`, ids `ids`, their
/// centres at `marker_radius_m` from the centre at 90, 210 and 330 degrees from +x, their axes parallel to
/// T's.
bool makeStewartTop(double plate_radius_m, double marker_radius_m, double side_m, DictionaryId dictionary,
                    const int ids[3], double plate_reflectance, TargetSpec* target, std::string* error);

/// Draws every marker's actual pose from its nominal one with the target's placement sigmas: a
/// translation N(0, sigma_m^2) per axis of the marker frame and a rotation exp(N(0, sigma_rad^2 I)) about
/// its centre; deterministic by `seed`. Without sigmas the actual poses are the nominal ones.
void applyPlacementError(std::uint64_t seed, TargetSpec* target);

}  // namespace fidpose
