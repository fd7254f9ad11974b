// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_targets.hpp"

#include <cmath>

#include "geometry/so3.hpp"
#include "sim/rng.hpp"

namespace fidpose {
namespace {

bool sameMarker(const MapMarker& a, const MapMarker& b) {
  if (a.kind != b.kind) return false;
  return a.kind == MarkerKind::kDots ? a.id == b.id : a.dictionary == b.dictionary && a.id == b.id;
}

std::string markerName(const MapMarker& m) {
  if (m.kind == MarkerKind::kDots) return "dot marker " + std::to_string(m.id);
  return std::string(dictionary(m.dictionary).name) + " id " + std::to_string(m.id);
}

// Adds `m` after the map schema's checks and a uniqueness check within the target.
bool addMarker(const MapMarker& m, const Pose& T_T_M, TargetSpec* target, std::string* error) {
  const MarkerFault fault = checkMarker(m);
  if (!fault.ok()) {
    *error = markerName(m) + ": " + fault.field + " " + fault.reason;
    return false;
  }
  for (const MapMarker& other : target->markers) {
    if (sameMarker(other, m)) {
      *error = markerName(m) + " appears twice on the target";
      return false;
    }
  }
  MapMarker placed = m;
  placed.setPose(T_T_M);
  target->markers.push_back(placed);
  target->T_T_M_actual.push_back(placed.T_T_M());
  return true;
}

Plate rectanglePlate(const Pose& T_T_P, double half_w, double half_h, double reflectance) {
  Plate p;
  p.T_T_P = T_T_P;
  p.reflectance = reflectance;
  p.vertices_m = {{-half_w, half_h}, {half_w, half_h}, {half_w, -half_h}, {-half_w, -half_h}};
  return p;
}

}  // namespace

bool addGrid(const GridLayout& g, const Pose& T_T_P, double plate_half_w_m, double plate_half_h_m,
             double plate_reflectance, TargetSpec* target, std::string* error) {
  if (g.rows < 1 || g.cols < 1 || g.rows > 64 || g.cols > 64) {
    *error = "grid rows and cols must be 1..64";
    return false;
  }
  if (!(g.side_m > 0.0) || !std::isfinite(g.side_m) || !(g.gap_m >= 0.0) || !std::isfinite(g.gap_m) ||
      !(g.margin_m >= 0.0) || !std::isfinite(g.margin_m)) {
    *error = "grid side must be positive, gap and margin non-negative";
    return false;
  }
  const double pitch = g.side_m + g.gap_m;
  const double grid_half_w = 0.5 * ((g.cols - 1) * pitch + g.side_m);
  const double grid_half_h = 0.5 * ((g.rows - 1) * pitch + g.side_m);
  double half_w = grid_half_w + g.margin_m;
  double half_h = grid_half_h + g.margin_m;
  if (plate_half_w_m > 0.0 || plate_half_h_m > 0.0) {
    if (grid_half_w > plate_half_w_m + 1e-12 || grid_half_h > plate_half_h_m + 1e-12) {
      *error = "the marker grid (" + std::to_string(2 * grid_half_w) + " x " +
               std::to_string(2 * grid_half_h) + " m) does not fit its face (" +
               std::to_string(2 * plate_half_w_m) + " x " + std::to_string(2 * plate_half_h_m) + " m)";
      return false;
    }
    half_w = plate_half_w_m;
    half_h = plate_half_h_m;
  }
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const int id = g.first_id + r * g.cols + c;
      Pose T_P_M = Pose::Identity();
      T_P_M.translation() =
          Eigen::Vector3d((c - 0.5 * (g.cols - 1)) * pitch, (0.5 * (g.rows - 1) - r) * pitch, 0);
      const MapMarker m = g.style == MarkerStyle::kDots
                              ? MapMarker::dotted(id, g.side_m, Pose::Identity())
                              : MapMarker::coded(g.dictionary, id, g.side_m, Pose::Identity());
      if (!addMarker(m, T_T_P * T_P_M, target, error)) return false;
    }
  }
  target->plates.push_back(rectanglePlate(T_T_P, half_w, half_h, plate_reflectance));
  return true;
}

Pose boxFaceFrame(BoxFace face, const Eigen::Vector3d& size_m, double* half_w_m, double* half_h_m) {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ(), up = Eigen::Vector3d::UnitY();
  double depth = 0.0;
  switch (face) {
    case BoxFace::kPlusX:
      n = Eigen::Vector3d::UnitX();
      up = Eigen::Vector3d::UnitZ();
      depth = size_m.x();
      break;
    case BoxFace::kMinusX:
      n = -Eigen::Vector3d::UnitX();
      up = Eigen::Vector3d::UnitZ();
      depth = size_m.x();
      break;
    case BoxFace::kPlusY:
      n = Eigen::Vector3d::UnitY();
      up = Eigen::Vector3d::UnitZ();
      depth = size_m.y();
      break;
    case BoxFace::kMinusY:
      n = -Eigen::Vector3d::UnitY();
      up = Eigen::Vector3d::UnitZ();
      depth = size_m.y();
      break;
    case BoxFace::kPlusZ:
      n = Eigen::Vector3d::UnitZ();
      up = Eigen::Vector3d::UnitY();
      depth = size_m.z();
      break;
    case BoxFace::kMinusZ:
      n = -Eigen::Vector3d::UnitZ();
      up = Eigen::Vector3d::UnitY();
      depth = size_m.z();
      break;
  }
  const Eigen::Vector3d x = up.cross(n);
  Eigen::Matrix3d R;
  R << x, up, n;
  // Half extents along the face's x and y: the box's sizes along those axes.
  *half_w_m = 0.5 * std::abs(x.dot(size_m));
  *half_h_m = 0.5 * std::abs(up.dot(size_m));
  return makePose(R, 0.5 * depth * n);
}

bool boxFaceFromName(const std::string& name, BoxFace* face) {
  static const struct {
    const char* name;
    BoxFace face;
  } kFaces[] = {{"+x", BoxFace::kPlusX},  {"-x", BoxFace::kMinusX}, {"+y", BoxFace::kPlusY},
                {"-y", BoxFace::kMinusY}, {"+z", BoxFace::kPlusZ},  {"-z", BoxFace::kMinusZ}};
  for (const auto& f : kFaces) {
    if (name == f.name) {
      *face = f.face;
      return true;
    }
  }
  return false;
}

bool makeStewartTop(double plate_radius_m, double marker_radius_m, double side_m, DictionaryId dict,
                    const int ids[3], double plate_reflectance, TargetSpec* target, std::string* error) {
  if (!(plate_radius_m > 0.0) || !(marker_radius_m >= 0.0) || !(side_m > 0.0) ||
      !std::isfinite(plate_radius_m + marker_radius_m + side_m)) {
    *error = "plate radius and marker side must be positive, marker radius non-negative";
    return false;
  }
  // The marker's farthest corner must stay on the hexagon (its inscribed circle, to be simple).
  const double inscribed = plate_radius_m * std::sqrt(3.0) / 2.0;
  if (marker_radius_m + side_m / std::sqrt(2.0) > inscribed) {
    *error =
        "the markers do not fit on the plate (marker_radius_m + side_m / sqrt(2) must be at most the "
        "hexagon's inscribed radius " +
        std::to_string(inscribed) + " m)";
    return false;
  }
  for (int k = 0; k < 3; ++k) {
    const double a = (90.0 + 120.0 * k) * M_PI / 180.0;
    const Pose T_T_M = makePose(Eigen::Matrix3d::Identity(),
                                marker_radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
    if (!addMarker(MapMarker::coded(dict, ids[k], side_m, Pose::Identity()), T_T_M, target, error))
      return false;
  }
  Plate plate;
  plate.reflectance = plate_reflectance;
  for (int k = 0; k < 6; ++k) {
    const double a = (30.0 + 60.0 * k) * M_PI / 180.0;
    plate.vertices_m.emplace_back(plate_radius_m * std::cos(a), plate_radius_m * std::sin(a));
  }
  target->plates.push_back(plate);
  return true;
}

void applyPlacementError(std::uint64_t seed, TargetSpec* target) {
  target->T_T_M_actual.clear();
  Rng rng(seed);
  for (const MapMarker& m : target->markers) {
    Pose T = m.T_T_M();
    if (target->placement_sigma_m > 0.0 || target->placement_sigma_rad > 0.0) {
      const Eigen::Vector3d dt(rng.gaussian(), rng.gaussian(), rng.gaussian());
      const Eigen::Vector3d dr(rng.gaussian(), rng.gaussian(), rng.gaussian());
      // Both in the marker's own frame: T_T_M_actual = T_T_M * [exp(dr), dt].
      T = T * makePose(expSO3(target->placement_sigma_rad * dr), target->placement_sigma_m * dt);
    }
    target->T_T_M_actual.push_back(T);
  }
}

TrajectorySample targetSample(const TargetSpec& target, int frame) {
  if (target.trajectory.empty()) return {};
  if (frame < static_cast<int>(target.trajectory.size()))
    return target.trajectory[static_cast<std::size_t>(frame)];
  TrajectorySample s = target.trajectory.back();
  s.v_B.setZero();
  s.w_B.setZero();
  s.rotation_centre_B = s.T_B_T.translation();
  return s;
}

}  // namespace fidpose
