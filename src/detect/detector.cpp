// SPDX-License-Identifier: Apache-2.0
#include "detect/detector.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "detect/contours.hpp"
#include "detect/corner_refine.hpp"
#include "detect/decode.hpp"
#include "detect/dot_reader.hpp"
#include "detect/edge_refine.hpp"
#include "detect/quad_fit.hpp"
#include "detect/threshold.hpp"
#include "detect/undistortion_map.hpp"
#include "dots/dot_layout.hpp"

namespace fidpose {

class DetectorImpl {
 public:
  Status init(const DetectorLimits& limits, const DetectorParams& params, MonotonicClockNs clock);
  Status detect(const ImageView& image, const PixelRect* roi);
  Status setCamera(const CameraModel& camera);
  void clearCamera();

  DetectorLimits limits_;
  DetectorParams params_;
  MonotonicClockNs clock_ = nullptr;
  AdaptiveThreshold threshold_;
  ContourTracer tracer_;
  FixedVector<Quad> quads_;
  FixedVector<MarkerDetection> markers_;
  DictionaryMatcher matchers_[kMaxDictionariesPerPass];
  DetectorStats stats_;
  DetectorTimings timings_;
  QuadFilter quad_filter_;
  ImageView image_;
  // The region of the pass in progress and which of its edges cut the image (contours that reach a cut
  // edge belong to regions the cut may have changed: they are dropped).
  PixelRect region_;
  bool cut_left_ = false, cut_top_ = false, cut_right_ = false, cut_bottom_ = false;
  bool initialized_ = false;
  // The camera of setCamera: its image size, and its undistortion table when it has distortion.
  bool has_camera_ = false;
  int camera_width_ = 0;
  int camera_height_ = 0;
  UndistortionMap undistortion_;
  float tone_[256] = {};  // linear intensity of each grey level under params_.tone_gamma
  bool tone_active_ = false;

 private:
  std::int64_t now() const { return clock_ ? clock_() : 0; }
  static bool onContour(void* self, const ContourPoint* points, int count);
  bool reachesCutEdge(const ContourPoint* points, int count) const;
  bool decodeQuad(const Quad& quad, MarkerDetection* out);
  bool cornersInside(const MarkerDetection& det) const;
  /// `white_level` (optional) receives the matched marker's white cells over its surround
  /// (inksConsistent).
  bool decodeCoded(const Point2 corners[4], MarkerDetection* out, int* grid_used,
                   GridCode* code_used = nullptr, double* white_level = nullptr);
};

namespace {

// A correction flips bits whose cells read one way to the other. Noise and blur make errors in cells that
// read unclearly (low confidence); a cell that reads clearly wrong is damage (dirt, a glint) or means the
// quad is not this marker at all but junk that lies within the correction capacity, and junk needs many
// such flips. So of the corrected bits at most `max_confident` may have been read confidently: half the
// capacity by default, none on markers whose cells are only a few pixels wide (there a confident misread
// means the cells were sampled in the wrong places).
constexpr double kConfidentBit = 0.6;
constexpr double kSmallCellPx = 4.0;

bool correctionsPlausible(const GridCode& code, const Dictionary& dict, const CodeMatch& m,
                          int max_confident) {
  const int n = dict.marker_size;
  std::uint64_t expected = dict.codes[m.id];
  for (int k = 0; k < m.rotation; ++k) expected = rotateCode90(expected, n);
  const int bits = n * n;
  std::uint64_t flipped = (expected ^ code.bits) & ((bits == 64) ? ~0ull : ((1ull << bits) - 1));
  int confident = 0;
  while (flipped != 0) {
    const int b = std::countr_zero(flipped);  // bit b is cell index bits - 1 - b in code order
    confident += code.confidence[bits - 1 - b] > kConfidentBit;
    flipped &= flipped - 1;
  }
  return confident <= max_confident;
}

double smallestCellPx(const Point2 q[4], int grid) {
  double shortest = 1e300;
  for (int i = 0; i < 4; ++i) {
    const Point2 e = q[(i + 1) % 4] - q[i];
    shortest = std::min(shortest, dot(e, e));
  }
  return std::sqrt(shortest) / grid;
}

// A marker is printed in two inks on one paper: its quiet zone is bright, and its white cells are about as
// bright as the quiet zone. The ring just outside the quad must be brighter than the border by half the
// code's contrast (a grey surround that a local threshold cut into a dark ring around a marker, whose
// outline is then a larger quad, fails), and the white cells must reach kMinWhiteLevel of the way from
// the border to the surround (a dark shape partly covered by a grey one, read as a code, fails).
constexpr double kMinWhiteLevel = 0.5;

// `white_over_surround` receives the white cells' level over the surround's, both above the border's: the
// height of the border's inner edge in units of its outer edge, for the corner refinement (a marker
// printed straight onto a grey surface has its white cells brighter than what is outside its border).
bool inksConsistent(const ImageView& image, const Point2 q[4], int grid, const double* cells,
                    const GridCode& code, double* white_over_surround) {
  const double surround = surroundMean(image, q, grid);
  const double border = borderMean(cells, grid);
  const double ratio = (code.bright - border) / (surround - border);
  *white_over_surround = std::isfinite(ratio) ? std::clamp(ratio, 0.5, 2.5) : 1.0;
  return surround - border >= 0.5 * code.contrast &&
         code.bright - border >= kMinWhiteLevel * (surround - border);
}

Status checkParams(const DetectorLimits& l, const DetectorParams& p) {
  if (l.max_width < 1 || l.max_height < 1 || l.max_width > DetectorLimits::kMaxImageSide ||
      l.max_height > DetectorLimits::kMaxImageSide) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "detector limits: max_width/max_height not in 1..16384");
  }
  if (l.max_candidates < 1 || l.max_markers < 1) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "detector limits: max_candidates and max_markers must be >= 1");
  }
  if (l.max_contour_points < 16) {
    return Status::failure(StatusCode::kInvalidArgument, "detector limits: max_contour_points must be >= 16");
  }
  if (p.threshold_tile_px < 2 || p.threshold_tile_px > 32) {
    return Status::failure(StatusCode::kInvalidArgument, "detector params: threshold_tile_px not in 2..32");
  }
  if (!(p.tone_gamma >= 0.2 && p.tone_gamma <= 5.0)) {
    return Status::failure(StatusCode::kInvalidArgument, "detector params: tone_gamma not in 0.2..5");
  }
  if (p.min_contrast < 1 || p.min_contrast > 255) {
    return Status::failure(StatusCode::kInvalidArgument, "detector params: min_contrast not in 1..255");
  }
  if (p.min_region_px < 0 || p.min_region_px > 1 << 16) {
    return Status::failure(StatusCode::kInvalidArgument, "detector params: min_region_px not in 0..65536");
  }
  // Written so that NaN fails every test.
  if (!(p.min_side_px >= 2.0 && p.min_side_px < 1e6) ||
      !(p.min_perimeter_px >= 8.0 && p.min_perimeter_px < 1e7) ||
      !(p.max_perimeter_frac > 0.0 && p.max_perimeter_frac <= 100.0) ||
      !(p.dp_epsilon_frac > 0.0 && p.dp_epsilon_frac <= 0.25) ||
      !(p.min_border_px >= 0.0 && p.min_border_px < 1e6)) {
    return Status::failure(
        StatusCode::kInvalidArgument,
        "detector params: min_side_px, min_perimeter_px, max_perimeter_frac, dp_epsilon_frac or "
        "min_border_px out of range");
  }
  if (p.dictionary_count < 0 || p.dictionary_count > kMaxDictionariesPerPass ||
      (p.dictionary_count == 0 && !p.detect_dots)) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "detector params: dictionary_count must be 1..4 (or 0 with detect_dots)");
  }
  for (int i = 0; i < p.dictionary_count; ++i) {
    const int v = static_cast<int>(p.dictionaries[i]);
    if (v < 0 || v >= kDictionaryCount) {
      return Status::failure(StatusCode::kInvalidArgument, "detector params: unknown dictionary id");
    }
  }
  if (p.max_dots < 1 || p.max_dots > kMaxDots) {
    return Status::failure(StatusCode::kInvalidArgument, "detector params: max_dots not in 1..9");
  }
  if (!(p.max_border_error_frac >= 0.0 && p.max_border_error_frac < 1.0)) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "detector params: max_border_error_frac not in [0, 1)");
  }
  return Status::success();
}

}  // namespace

Status DetectorImpl::init(const DetectorLimits& limits, const DetectorParams& params,
                          MonotonicClockNs clock) {
  // Checked before anything is touched: a refused init leaves a working detector as it was.
  const Status s = checkParams(limits, params);
  if (!s.ok()) return s;
  DictionaryMatcher matchers[kMaxDictionariesPerPass];
  for (int i = 0; i < params.dictionary_count; ++i) {
    const Status m = matchers[i].init(dictionary(params.dictionaries[i]), params.max_correction_bits);
    if (!m.ok()) return m;
  }
  limits_ = limits;
  params_ = params;
  clock_ = clock;
  if (!threshold_.init(limits.max_width, limits.max_height, params.threshold_tile_px, params.min_contrast)) {
    return Status::failure(StatusCode::kInvalidArgument, "detector: threshold buffers");
  }
  if (!tracer_.init(limits.max_contour_points)) {
    return Status::failure(StatusCode::kInvalidArgument, "detector: contour buffer");
  }
  quads_.allocate(static_cast<std::size_t>(limits.max_candidates));
  markers_.allocate(static_cast<std::size_t>(limits.max_markers));
  for (int i = 0; i < kMaxDictionariesPerPass; ++i) matchers_[i] = std::move(matchers[i]);
  prepareEdgeModel();
  tone_active_ = params.tone_gamma != 1.0;
  for (int v = 0; v < 256; ++v) tone_[v] = static_cast<float>(255.0 * std::pow(v / 255.0, params.tone_gamma));
  clearCamera();
  initialized_ = true;
  return Status::success();
}

Status DetectorImpl::setCamera(const CameraModel& camera) {
  if (!initialized_) {
    return Status::failure(StatusCode::kInvalidArgument, "detector: setCamera before a successful init");
  }
  const Status valid = camera.validate();
  if (!valid.ok()) return valid;
  if (camera.width() > limits_.max_width || camera.height() > limits_.max_height) {
    return Status::failure(StatusCode::kCapacityExceeded,
                           "detector: the camera's image is larger than the detector's limits");
  }
  if (camera.hasDistortion()) {
    const Status s = undistortion_.init(camera);
    if (!s.ok()) {
      clearCamera();
      return s;
    }
  } else {
    undistortion_.reset();
  }
  has_camera_ = true;
  camera_width_ = camera.width();
  camera_height_ = camera.height();
  return Status::success();
}

void DetectorImpl::clearCamera() {
  undistortion_.reset();
  has_camera_ = false;
  camera_width_ = 0;
  camera_height_ = 0;
}

bool DetectorImpl::reachesCutEdge(const ContourPoint* points, int count) const {
  if (!(cut_left_ || cut_top_ || cut_right_ || cut_bottom_)) return false;
  const int x_lo = cut_left_ ? region_.x0 : -1;
  const int y_lo = cut_top_ ? region_.y0 : -1;
  const int x_hi = cut_right_ ? region_.x0 + region_.width - 1 : 1 << 30;
  const int y_hi = cut_bottom_ ? region_.y0 + region_.height - 1 : 1 << 30;
  for (int i = 0; i < count; ++i) {
    if (points[i].x == x_lo || points[i].y == y_lo || points[i].x == x_hi || points[i].y == y_hi) return true;
  }
  return false;
}

bool DetectorImpl::onContour(void* self, const ContourPoint* points, int count) {
  auto* d = static_cast<DetectorImpl*>(self);
  Quad q;
  const std::int64_t t0 = d->now();
  const bool is_quad = fitQuad(points, count, d->quad_filter_, &q) && !d->reachesCutEdge(points, count);
  d->timings_.quads_ns += d->now() - t0;
  if (!is_quad) return true;
  ++d->stats_.quads;
  if (!d->quads_.push(q)) ++d->stats_.candidates_dropped;
  return true;
}

bool DetectorImpl::decodeCoded(const Point2 corners[4], MarkerDetection* out, int* grid_used,
                               GridCode* code_used, double* white_level_used) {
  double cells[kMaxGrid * kMaxGrid];
  int read_grid = -1;
  double white_level = 1.0;
  GridCode code;
  bool have_code = false;
  bool found = false;
  int best_distance = 1 << 20;
  for (int i = 0; i < params_.dictionary_count; ++i) {
    const Dictionary& dict = *matchers_[i].dict();
    const int grid = dict.marker_size + 2;
    if (grid != read_grid) {
      read_grid = grid;
      have_code = false;
      if (!readCellGrid(image_, corners, grid, cells)) continue;
      const int border_cells = 4 * (grid - 1);
      const int max_border_errors = static_cast<int>(params_.max_border_error_frac * border_cells);
      have_code = readGridCode(cells, grid, params_.min_contrast, max_border_errors, &code) &&
                  inksConsistent(image_, corners, grid, cells, code, &white_level);
    }
    if (!have_code) continue;
    const std::optional<CodeMatch> m = matchers_[i].match(code.bits);
    if (!m || m->distance >= best_distance) continue;
    const int max_confident = smallestCellPx(corners, grid) < kSmallCellPx ? 0
                              : params_.max_confident_corrections >= 0     ? params_.max_confident_corrections
                                                                           : matchers_[i].maxCorrection() / 2;
    if (m->distance > 0 && !correctionsPlausible(code, dict, *m, max_confident)) {
      ++stats_.rejected_corrections;
      continue;
    }
    best_distance = m->distance;
    found = true;
    out->kind = MarkerKind::kDictionary;
    out->dictionary = dict.id;
    out->id = m->id;
    out->corrected_bits = m->distance;
    out->margin = code.margin;
    // Printed corner i sits at quad corner (i - rotation) mod 4 (rotation counter-clockwise, numpy).
    for (int c = 0; c < 4; ++c) out->corners[c] = corners[(c - m->rotation + 4) % 4];
    *grid_used = grid;
    if (code_used) *code_used = code;
    if (white_level_used) *white_level_used = white_level;
  }
  return found;
}

bool DetectorImpl::cornersInside(const MarkerDetection& det) const {
  const double lo = params_.min_border_px;
  const double hi_x = image_.width - 1 - params_.min_border_px;
  const double hi_y = image_.height - 1 - params_.min_border_px;
  for (const Point2& c : det.corners) {
    if (!(c.x >= lo && c.y >= lo && c.x <= hi_x && c.y <= hi_y)) return false;
  }
  return true;
}

bool DetectorImpl::decodeQuad(const Quad& quad, MarkerDetection* out) {
  int grid = 0;
  double white_level = 1.0;
  bool ok = params_.dictionary_count > 0 && decodeCoded(quad.corners, out, &grid, nullptr, &white_level);
  if (!ok && params_.detect_dots) {
    DotReading dots;
    if (readDotMarker(image_, quad.corners, params_.min_contrast, params_.max_dots, &dots)) {
      out->kind = MarkerKind::kDots;
      out->id = dots.dots;
      out->corrected_bits = 0;
      out->margin = dots.margin;
      for (int c = 0; c < 4; ++c) out->corners[c] = quad.corners[c];
      grid = 8;
      ok = true;
    }
  }
  if (!ok) return false;
  if (params_.refine_corners) {
    const std::int64_t t0 = now();
    refineCorners(image_, grid, out, undistortion_.active() ? &undistortion_ : nullptr, white_level,
                  tone_active_ ? tone_ : nullptr);
    timings_.refine_ns += now() - t0;
    // The quad's corners keep min_border_px inside the image; a refined corner beyond that bound was
    // fitted from sides the image cuts off, and its place is not measured: the marker is refused.
    if (!cornersInside(*out)) {
      ++stats_.rejected_outside;
      return false;
    }
    // A code that needed corrections when read through the pixel-level corners is read again through
    // the refined ones, which place the cells better; it is kept only when it reads as the same marker
    // in the same orientation. Small, steep markers misread as another id are caught here.
    if (out->kind == MarkerKind::kDictionary && out->corrected_bits > 0) {
      MarkerDetection again;
      int grid_again = 0;
      GridCode code_again;
      const bool reread = decodeCoded(out->corners, &again, &grid_again, &code_again);
      if (!reread || again.id != out->id || again.dictionary != out->dictionary ||
          again.corners[0].x != out->corners[0].x || again.corners[0].y != out->corners[0].y) {
        ++stats_.rejected_reread;
        return false;
      }
      out->corrected_bits = again.corrected_bits;
      out->margin = again.margin;
    }
  } else {
    for (int c = 0; c < 4; ++c) setCoarseCornerSigma(out, c);
  }
  return true;
}

Status DetectorImpl::detect(const ImageView& image, const PixelRect* roi) {
  markers_.clear();
  quads_.clear();
  stats_ = DetectorStats{};
  timings_ = DetectorTimings{};
  if (!initialized_) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "detect: the detector was not initialised (init failed or was not called)");
  }
  if (!image.valid()) {
    return Status::failure(StatusCode::kInvalidArgument, "detect: image view is empty or its stride < width");
  }
  if (image.width > limits_.max_width || image.height > limits_.max_height) {
    return Status::failure(StatusCode::kCapacityExceeded, "detect: image larger than the detector's limits");
  }
  if (has_camera_ && (image.width != camera_width_ || image.height != camera_height_)) {
    return Status::failure(StatusCode::kInvalidArgument, "detect: image size differs from the camera's");
  }
  region_ = {0, 0, image.width, image.height};
  if (roi != nullptr) {
    // Clipped in 64 bits: a rectangle far outside the image must not overflow.
    const auto clip = [](std::int64_t v, int hi) {
      return static_cast<int>(std::clamp<std::int64_t>(v, 0, hi));
    };
    const int x0 = clip(roi->x0, image.width);
    const int y0 = clip(roi->y0, image.height);
    const int x1 = clip(static_cast<std::int64_t>(roi->x0) + std::max(roi->width, 0), image.width);
    const int y1 = clip(static_cast<std::int64_t>(roi->y0) + std::max(roi->height, 0), image.height);
    region_ = {x0, y0, x1 - x0, y1 - y0};
    if (region_.empty()) return Status::success();  // nothing of the image to search
  }
  cut_left_ = region_.x0 > 0;
  cut_top_ = region_.y0 > 0;
  cut_right_ = region_.x0 + region_.width < image.width;
  cut_bottom_ = region_.y0 + region_.height < image.height;
  image_ = image;
  const std::int64_t t0 = now();
  threshold_.apply(image, region_);
  const std::int64_t t1 = now();
  timings_.threshold_ns = t1 - t0;

  quad_filter_.min_side_px = params_.min_side_px;
  quad_filter_.min_perimeter_px = params_.min_perimeter_px;
  quad_filter_.max_perimeter_px = params_.max_perimeter_frac * std::max(image.width, image.height);
  quad_filter_.dp_epsilon_frac = params_.dp_epsilon_frac;
  quad_filter_.min_border_px = params_.min_border_px;
  quad_filter_.image_width = image.width;
  quad_filter_.image_height = image.height;
  // Tracing removes small regions and fits quads as it goes; the quad fits' time is taken out of it.
  const ContourStats cs =
      tracer_.trace(threshold_.binary(), threshold_.outStride(), region_.width, region_.height,
                    params_.min_region_px, &DetectorImpl::onContour, this, region_.x0, region_.y0);
  const std::int64_t t2 = now();
  timings_.contours_ns = t2 - t1 - timings_.quads_ns;
  stats_.contours = cs.outer + cs.holes;
  stats_.small_regions_removed = cs.small_regions;
  stats_.contours_abandoned = cs.abandoned;

  for (const Quad& q : quads_) {
    MarkerDetection det;
    if (!decodeQuad(q, &det)) {
      ++stats_.rejected_decode;
      continue;
    }
    if (!markers_.push(det)) ++stats_.markers_dropped;
  }
  const std::int64_t t3 = now();
  timings_.decode_ns = t3 - t2 - timings_.refine_ns;
  timings_.total_ns = t3 - t0;
  return Status::success();
}

Detector::Detector() : impl_(new DetectorImpl) {}
Detector::~Detector() = default;

Status Detector::init(const DetectorLimits& limits, const DetectorParams& params, MonotonicClockNs clock) {
  return impl_->init(limits, params, clock);
}
Status Detector::setCamera(const CameraModel& camera) { return impl_->setCamera(camera); }
void Detector::clearCamera() { impl_->clearCamera(); }
Status Detector::detect(const ImageView& image) { return impl_->detect(image, nullptr); }
Status Detector::detect(const ImageView& image, const PixelRect& roi) { return impl_->detect(image, &roi); }
const FixedVector<MarkerDetection>& Detector::markers() const { return impl_->markers_; }
const DetectorStats& Detector::stats() const { return impl_->stats_; }
const DetectorTimings& Detector::timings() const { return impl_->timings_; }
const DetectorParams& Detector::params() const { return impl_->params_; }

}  // namespace fidpose
