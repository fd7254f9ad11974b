// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>

#include "camera/camera_model.hpp"
#include "core/clock.hpp"
#include "core/fixed_vector.hpp"
#include "core/geometry2d.hpp"
#include "core/status.hpp"
#include "detect/detection.hpp"
#include "dict/dictionary.hpp"
#include "image/image_view.hpp"

namespace fidpose {

/// Sizes the detector allocates for at init. Inputs beyond them are dropped and counted, never UB.
struct DetectorLimits {
  /// Largest max_width and max_height init() accepts, pixels: the largest image side the detector takes.
  static constexpr int kMaxImageSide = 16384;
  int max_width = 2208;
  int max_height = 1242;
  int max_candidates = 1024;         ///< quadrilateral candidates per frame
  int max_markers = 256;             ///< decoded markers per frame
  int max_contour_points = 1 << 16;  ///< points of one traced contour; longer contours are abandoned
};

inline constexpr int kMaxDictionariesPerPass = 4;

/// Tuning of the detection pipeline. Defaults suit 8-bit camera images of printed markers.
struct DetectorParams {
  // Threshold (detect/threshold.hpp): a pixel is dark when below the mid-point of the local min and max
  // over a 3x3 neighbourhood of tiles; a tile whose neighbourhood has less than `min_contrast` grey levels
  // of range is uniform and is dark or bright as a whole, decided at a coarser scale.
  int threshold_tile_px = 4;
  int min_contrast = 24;
  // Connected dark regions with fewer pixels than this are removed before quad fitting.
  int min_region_px = 4;
  // Quad filters.
  double min_side_px = 6.0;  ///< shortest side of an accepted quad
  double min_perimeter_px = 24.0;
  double max_perimeter_frac = 4.0;  ///< perimeter at most this times the image's larger side
  double dp_epsilon_frac = 0.04;    ///< Douglas-Peucker tolerance as a fraction of the perimeter
  double min_border_px = 1.0;       ///< corners closer than this to the image edge are rejected
  // Decoding.
  DictionaryId dictionaries[kMaxDictionariesPerPass] = {DictionaryId::DICT_6X6_250};
  int dictionary_count = 1;
  int max_correction_bits = -1;  ///< -1: each dictionary's default capacity
  /// Of the corrected bits, how many may have been read clearly the other way (damage rather than noise).
  /// -1: half the correction capacity. Markers with cells under 4 px get none.
  int max_confident_corrections = -1;
  double max_border_error_frac = 0.15;  ///< fraction of border cells allowed to read white (coded markers)
  // Dot markers (the spacecraft paper's, dots/dot_layout.hpp): a black square frame with 1..max_dots
  // round dots laid out as die faces, black on white or white on black.
  bool detect_dots = false;
  int max_dots = 9;
  // Subpixel refinement.
  bool refine_corners = true;
  /// The camera's tone curve, out = 255 (in / 255)^(1 / tone_gamma) (0.2..5; 1: linear). The sides are
  /// fitted in linear intensity: under a tone curve the blurred step is lopsided and an edge fitted to the
  /// grey levels as they are sits most of a blur sigma towards the dark side. sRGB is close to 2.2.
  double tone_gamma = 1.0;
};

/// Per-stage timing of the last frame, nanoseconds (0 when the detector has no clock).
struct DetectorTimings {
  std::int64_t threshold_ns = 0;
  /// Border following with the removal of small regions (they are dropped as their border is traced).
  std::int64_t contours_ns = 0;
  std::int64_t quads_ns = 0;   ///< Douglas-Peucker and quad filters
  std::int64_t decode_ns = 0;  ///< cell reading, dictionary matching, dot identification
  std::int64_t refine_ns = 0;  ///< subpixel corners and their uncertainty
  std::int64_t total_ns = 0;
};

/// Counters of the last frame.
struct DetectorStats {
  int contours = 0;               ///< traced contours
  int small_regions_removed = 0;  ///< regions under min_region_px
  int contours_abandoned = 0;     ///< longer than max_contour_points
  int quads = 0;                  ///< candidates that passed the quad filters
  int candidates_dropped = 0;     ///< candidates beyond max_candidates
  int markers_dropped = 0;        ///< decoded markers beyond max_markers
  int rejected_decode = 0;        ///< quads that decoded to nothing (rejected_reread included)
  int rejected_corrections = 0;   ///< codes whose corrections would flip confidently read bits
  int rejected_reread = 0;        ///< corrected codes that did not read the same through refined corners
  int rejected_outside = 0;       ///< markers whose refined corners left the image (min_border_px applies)
};

class DetectorImpl;

/// The fiducial marker detector.
///
///     Detector det;
///     if (!det.init(DetectorLimits{}, DetectorParams{}).ok()) ...;   // allocates everything
///     det.detect(view);                                              // allocates nothing
///     for (const MarkerDetection& m : det.markers()) ...
///
/// With a calibrated, distorted lens, give the detector the camera once after init (setCamera): the
/// corners are then refined with the distortion taken out, still reported in pixels.
class Detector {
 public:
  Detector();
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  /// Checks the limits and parameters and allocates all scratch memory. `clock` may be null.
  Status init(const DetectorLimits& limits, const DetectorParams& params, MonotonicClockNs clock = nullptr);

  /// The camera the images come from. With lens distortion, the subpixel refinement fits each side of a
  /// marker as a straight line of the undistorted normalised plane (where a straight edge is straight), in
  /// a pixel band that follows the side's curve, intersects the sides there and maps the corners and their
  /// covariances back to pixels through the camera's projection: corners stay in pixels (OpenCV's
  /// convention), unbiased by the distortion. Without distortion nothing changes.
  ///
  /// Not for the frame path: with distortion it allocates a table of 8 bytes per pixel and unprojects
  /// every pixel once (about 0.2 s per megapixel on a desktop core). Call after init(); a new init() forgets
  /// the camera. Afterwards detect() refuses images whose size is not the camera's. Fails, keeping the
  /// previous camera, when the detector is not initialised, the camera does not validate, or its image
  /// is larger than the limits.
  Status setCamera(const CameraModel& camera);

  /// Forgets the camera given by setCamera (and frees its table): sides are straight image lines again.
  void clearCamera();

  /// Detects markers in `image`. Fails (and reports nothing) when the image is invalid or larger than
  /// the limits, or, with a camera set, not of the camera's size. Never allocates.
  Status detect(const ImageView& image);
  /// Detects markers only inside `roi` of `image` (the tracker's region of interest): only the region is
  /// binarised, traced and searched for quads. The region is clipped to the image; nothing left of it
  /// succeeds with no markers. The binary image inside the region is the whole image's, pixel for pixel,
  /// and decoding and refinement read the whole image, so a marker whose dark outline lies inside the
  /// region is reported exactly as detect() reports it (bit for bit, corners and covariances in the whole
  /// image's pixels, with or without a camera). A dark region that reaches the region's outermost row or
  /// column (where that is not the image's edge) may have been cut and is never reported. Fails as
  /// detect() does; stats and timings as detect(). Never allocates.
  Status detect(const ImageView& image, const PixelRect& roi);

  /// Results of the last detect().
  [[nodiscard]] const FixedVector<MarkerDetection>& markers() const;
  [[nodiscard]] const DetectorStats& stats() const;
  [[nodiscard]] const DetectorTimings& timings() const;
  [[nodiscard]] const DetectorParams& params() const;

 private:
  std::unique_ptr<DetectorImpl> impl_;
};

}  // namespace fidpose
