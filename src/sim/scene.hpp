// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "dict/dictionary.hpp"

namespace fidpose {

/// What a marker item is.
enum class MarkerStyle : std::uint8_t {
  kCoded,  ///< a dictionary marker (ArUco / AprilTag family); `id` is the dictionary id
  kDots,   ///< a dot marker (see dot_marker.hpp); `id` is the dot count k (1..kMaxDots)
};

/// Which way round a dot marker is printed.
enum class DotPolarity : std::uint8_t {
  kBlackDotsOnWhite,  ///< black frame, white interior, black dots (default)
  kWhiteDotsOnBlack,  ///< the whole square black, white dots
};

/// A planar marker in the camera frame.
///
/// Marker frame M (DESIGN.md): origin at the centre, x right, y up as printed, z out of the marker toward
/// the viewer. The black square has side `side_m`; its corners TL, TR, BR, BL are (-L/2, L/2, 0),
/// (L/2, L/2, 0), (L/2, -L/2, 0), (-L/2, -L/2, 0). For a coded marker the black square is the outer ring of
/// its (n+2) x (n+2) cell grid, cell = L / (n+2); a dot marker's cell is L / 8.
struct MarkerItem {
  MarkerStyle style = MarkerStyle::kCoded;
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;     ///< for kCoded
  int id = 0;                                               ///< dictionary id (kCoded) or dot count (kDots)
  double side_m = 0.1;                                      ///< L, metres: side of the black square
  Eigen::Isometry3d T_C_M = Eigen::Isometry3d::Identity();  ///< marker pose in the camera frame
  double quiet_zone_cells = 1.0;  ///< white margin around the black square, in cells (0 = none)
  DotPolarity dot_polarity = DotPolarity::kBlackDotsOnWhite;  ///< for kDots
  double black_reflectance = 0.0;                             ///< reflectance of the black parts (0..1)
  double white_reflectance = 1.0;  ///< reflectance of the white parts and the quiet zone (0..1)
};

/// A filled planar polygon (clutter, occluders, non-marker squares). Vertices are the range
/// [first_vertex, first_vertex + vertex_count) of Scene::polygon_vertices, in order (either orientation),
/// forming a simple polygon (non-self-intersecting; self-intersecting ones are filled by winding number).
struct PolygonItem {
  /// Pose of the polygon's plane in the camera frame; vertices are (x, y, 0) of that plane, metres.
  Eigen::Isometry3d T_C_P = Eigen::Isometry3d::Identity();
  /// When true, vertices are pixel coordinates (OpenCV convention) and T_C_P is ignored.
  bool image_space = false;
  /// When true, drawn after the markers (an occluder); otherwise before them.
  bool above_markers = false;
  int first_vertex = 0;
  int vertex_count = 0;
  double reflectance = 0.0;  ///< 0 = black level, 1 = white level
};

/// What fills the image before any item is drawn. Defined in image space. Uniform, gradient and
/// checkerboard are area-sampled exactly (pixel value = mean over the pixel's square); value noise, smooth
/// at the pixel scale (lattice spacing >= 2 px), is sampled at pixel centres.
enum class BackgroundKind : std::uint8_t {
  kUniform,         ///< reflectance `a`
  kLinearGradient,  ///< `a` at the image centre, changing by `slope_per_px` per pixel along `angle_rad`
  kValueNoise,      ///< smooth random texture: `a` + `b` * (fractal value noise in [-1, 1])
  kCheckerboard,    ///< axis-aligned squares of `cell_px`, alternating `a` and `b`, offset by `offset_px`
};

/// The background of a scene (reflectance units).
struct Background {
  BackgroundKind kind = BackgroundKind::kUniform;
  double a = 0.5;                ///< base reflectance
  double b = 0.0;                ///< second reflectance (checkerboard) or noise amplitude (value noise)
  double angle_rad = 0.0;        ///< gradient direction, from +x toward +y (image axes)
  double slope_per_px = 0.0;     ///< gradient: reflectance change per pixel
  double cell_px = 32.0;         ///< checkerboard cell or value-noise lattice spacing (coarsest octave), px
  double offset_px[2] = {0, 0};  ///< checkerboard origin, px
  int octaves = 3;               ///< value noise: octaves, each at half the spacing and half the amplitude
  std::uint64_t seed = 1;        ///< value noise lattice seed
};

/// Everything the renderer draws. Owned by the caller; reserve the vectors once and reuse them (clear()
/// keeps the capacity) so that building a scene per frame does not allocate.
///
/// Painter's order: background, polygons with above_markers == false (in order), markers (in order),
/// polygons with above_markers == true (in order).
struct Scene {
  Background background;
  std::vector<MarkerItem> markers;
  std::vector<PolygonItem> polygons;
  std::vector<Eigen::Vector2d> polygon_vertices;  ///< shared vertex storage of the polygons

  /// Empties the scene, keeping the vectors' capacity and the background.
  void clear() {
    markers.clear();
    polygons.clear();
    polygon_vertices.clear();
  }
};

}  // namespace fidpose
