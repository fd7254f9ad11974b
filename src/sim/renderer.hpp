// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "camera/pinhole_radtan.hpp"
#include "core/fixed_vector.hpp"
#include "core/status.hpp"
#include "image/image_view.hpp"
#include "sim/coverage_rasterizer.hpp"
#include "sim/marker_truth.hpp"
#include "sim/scene.hpp"
#include "sim/sensor.hpp"

namespace fidpose {

/// Sizes the renderer allocates for at init.
struct RendererLimits {
  int max_width = 2208;
  int max_height = 1242;
  int max_markers = 1024;  ///< ground-truth entries per frame; markers beyond are drawn but not reported
  /// Largest RenderParams::supersample K, 1..kMaxSupersample. Memory grows with its square: for K > 1
  /// about 20 K^2 + 4 K + 8 bytes per pixel of max_width x max_height (the rasteriser's two double
  /// accumulators and the clean image on the K-times grid, the blur's intermediate, the 1x images), 28
  /// for K = 1. K = 4 at 1280 x 960 is ~0.42 GB, so the default allocates only for the 1x path.
  int max_supersample = 1;
  /// Largest sub-exposure count of renderCleanExposure (motion blur), >= 1. Above 1, one more float image
  /// of the drawn grid is allocated (4 K^2 bytes per pixel, K = max_supersample), whatever the count.
  int max_exposure_subframes = 1;
};

/// How the clean image is drawn.
struct RenderParams {
  /// With lens distortion, straight 3D edges are followed by projected pieces of at most this length
  /// (pixels); without distortion edges are projected as single segments (exact).
  double max_segment_px = 1.0;
  /// Items with a vertex closer to the camera plane than this (metres, camera z) are skipped (counted).
  double min_depth_m = 1e-3;
  /// Supersampling factor k >= 1 (at most RendererLimits::max_supersample). k = 1: the clean image holds
  /// each pixel's exact area coverage and the sensor blurs those pixel values (discrete convolution;
  /// fast, but an edge's blurred profile then depends on its sub-pixel phase). k >= 2: the clean image is
  /// drawn on a k-times finer grid (supersample.hpp), and applySensor blurs that grid by the continuous
  /// Gaussian before averaging each k x k block into its pixel, as a camera forms an image: a straight
  /// edge's pixel values follow (box * Gaussian * step)(u) of the pixel centre's distance u to the edge,
  /// up to O(1/k^2). Set here rather than in SensorParams because the clean render's resolution is fixed
  /// when it is drawn; every applySensor of that render uses it. Ground truth is unaffected.
  int supersample = 1;
};

/// Counters of the last renderClean() (renderCleanExposure: summed over the sub-exposures, except
/// truth_dropped, which is that of the truth sub-scene).
struct RenderStats {
  int markers_drawn = 0;
  int polygons_drawn = 0;
  int items_skipped = 0;  ///< behind the camera / too close, or outside the distortion model's valid range
  int truth_dropped = 0;  ///< markers beyond RendererLimits::max_markers
  int segments = 0;       ///< projected segments accumulated
};

/// Renders synthetic camera frames of planar scenes with exact area sampling.
///
/// Every item is projected through the camera (edges subdivided so that lens distortion is followed), its
/// exact per-pixel area coverage computed analytically, and composited in painter's order over the
/// background into a clean radiance image (reflectance units, float), at the image's resolution or on a
/// k-times finer grid (RenderParams::supersample), or as the mean of several sub-exposures (motion blur,
/// renderCleanExposure). The sensor step (sensor.hpp) then applies blur (and, when supersampled, the
/// pixels' box integration), vignetting, levels, read and shot noise and the full well, and writes 8 bits.
/// After init nothing allocates.
///
///     Renderer r;  r.init(RendererLimits{});
///     r.render(scene, camera, sensor, seed, image.mut());      // clean + sensor in one go
///     for (const MarkerTruth& t : r.truth()) ...
///     // Monte Carlo: one clean render, many noise realisations
///     r.renderClean(scene, camera);
///     for (seed...) r.applySensor(sensor, seed, image.mut());
class Renderer {
 public:
  /// Allocates all buffers for the limits. Fails on non-positive sizes.
  Status init(const RendererLimits& limits);

  /// Draws the clean image of `scene` seen by `camera` (its width/height set the image size, which must
  /// be within the limits) and computes the ground truth of every marker. Fails with kCapacityExceeded
  /// when params.supersample exceeds RendererLimits::max_supersample, kInvalidArgument when it is < 1.
  Status renderClean(const Scene& scene, const PinholeRadtan& camera, const RenderParams& params = {});

  /// Motion blur: draws the clean image of one exposure as the mean of the clean images of the `count`
  /// scenes `sub_scenes[0..count-1]` (the scene at evenly spread instants of the exposure), each drawn
  /// as renderClean draws it. When supersampled the mean is taken on the fine grid, so the sensor's blur
  /// and box integration apply to the blurred scene as to a still one. The ground truth is that of
  /// `sub_scenes[truth_index]`, the scene at the frame's timestamp (e.g. the middle of an odd count).
  /// count == 1 is renderClean(sub_scenes[0], ...) exactly. Fails with kInvalidArgument when
  /// sub_scenes is null, count < 1 or truth_index is outside 0..count-1, kCapacityExceeded when count
  /// exceeds RendererLimits::max_exposure_subframes, and as renderClean for the camera and params.
  ///
  ///     Scene subs[5];                                   // reserved once; the target at t0 + (i - 2) dt
  ///     r.renderCleanExposure(subs, 5, camera, {}, 2);
  Status renderCleanExposure(const Scene* sub_scenes, int count, const PinholeRadtan& camera,
                             const RenderParams& params, int truth_index);

  /// Turns the last clean image into `out` (same size as the camera image) with `sensor` (sensor.hpp: blur,
  /// vignetting with the intrinsics of the last render, levels, read and shot noise, full well, 8 bits),
  /// the noise drawn from a generator seeded with `seed` (the sequence of Rng(seed).gaussian(), one sample
  /// per pixel in raster order). The blurred image (box-integrated when supersampled) is cached, so
  /// repeated calls with the same blur cost only the noise, whatever the supersampling. Deterministic:
  /// same clean image, sensor and seed give the same bytes. Fails with kInvalidArgument on bad sensor
  /// parameters (validateSensorParams), a wrong output size or nothing rendered yet.
  Status applySensor(const SensorParams& sensor, std::uint64_t seed, ImageViewMut out);

  /// renderClean + applySensor.
  Status render(const Scene& scene, const PinholeRadtan& camera, const SensorParams& sensor,
                std::uint64_t seed, ImageViewMut out, const RenderParams& params = {});

  /// Ground truth of the markers of the last renderClean, in Scene::markers order.
  [[nodiscard]] const FixedVector<MarkerTruth>& truth() const { return truth_; }
  [[nodiscard]] const RenderStats& stats() const { return stats_; }

  /// The clean radiance image of the last renderClean (reflectance units), row-major with cleanStride(),
  /// at the image's resolution: each pixel's area coverage (when supersampled, its k x k block's mean).
  [[nodiscard]] const float* cleanData() const { return clean_.data(); }
  [[nodiscard]] int cleanStride() const { return limits_.max_width; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// The camera of the last renderClean (its intrinsics place the vignetting).
  [[nodiscard]] const PinholeRadtan& camera() const { return camera_; }
  /// Supersampling factor of the last renderClean.
  [[nodiscard]] int supersample() const { return supersample_; }
  /// How many times applySensor has computed the blurred image (its cache missed) since init.
  [[nodiscard]] std::uint64_t blurCount() const { return blur_count_; }

 private:
  void drawMarker(const MarkerItem& m, const PinholeRadtan& cam, const RenderParams& p, double r2_max);
  void drawPolygon(const Scene& s, const PolygonItem& poly, const PinholeRadtan& cam, const RenderParams& p,
                   double r2_max);
  void composite();
  [[nodiscard]] Status checkRender(const PinholeRadtan& camera, const RenderParams& params) const;
  /// Starts a clean image of `camera` drawn at supersampling k: sizes, camera, counters, truth, target.
  void beginClean(const PinholeRadtan& camera, int k);
  /// Draws `scene` into target_ (background first), computing its ground truth when `with_truth`.
  void drawScene(const Scene& scene, const PinholeRadtan& camera, const RenderParams& params,
                 bool with_truth);
  /// Refreshes blurred_ when the clean image or the blur changed.
  void updateBlur(double sigma_px);
  [[nodiscard]] int fineStride() const { return limits_.max_width * limits_.max_supersample; }

  RendererLimits limits_;
  CoverageRasterizer raster_;
  FixedVector<float> clean_;      ///< reflectance, max_width x max_height
  FixedVector<float> fine_;       ///< reflectance on the K-times grid (K = max_supersample > 1), fineStride()
  FixedVector<float> tmp_;        ///< horizontal blur pass, max_width x (max_height K)
  FixedVector<float> blurred_;    ///< cached blurred clean image
  FixedVector<float> lattice_;    ///< value-noise lattice scratch
  FixedVector<float> accum_;      ///< sum of sub-exposures (max_exposure_subframes > 1), as target_
  FixedVector<float> noise_row_;  ///< one row of normal samples, max_width
  FixedVector<float> signal_row_;  ///< one row of signal above black, max_width
  FixedVector<float> col_rho2_;    ///< vignetting: ((u - cx) / fx)^2 per column, max_width
  FixedVector<MarkerTruth> truth_;
  RenderStats stats_;
  int width_ = 0;
  int height_ = 0;
  int supersample_ = 1;      ///< of the last renderClean
  PinholeRadtan camera_;     ///< of the last renderClean
  float* target_ = nullptr;  ///< where the items of the current renderClean are composited
  int target_stride_ = 0;
  std::uint64_t clean_version_ = 0;  ///< bumped by every renderClean
  std::uint64_t blurred_version_ = ~0ull;
  double blurred_sigma_ = -1.0;
  std::uint64_t blur_count_ = 0;
  bool initialized_ = false;
};

}  // namespace fidpose
