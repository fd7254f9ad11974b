// SPDX-License-Identifier: Apache-2.0
#include "detector_checks.hpp"

#include <cmath>
#include <sstream>

#include "dict/dictionary.hpp"

namespace fidpose::robustness {

namespace {
constexpr std::size_t kKeptViolations = 25;
}

void Violations::add(const std::string& what, const std::string& why) {
  ++count_;
  if (first_.size() < kKeptViolations) first_.push_back(what + ": " + why);
}

std::string Violations::report() const {
  std::ostringstream out;
  out << count_ << " violation(s)";
  for (const std::string& line : first_) out << "\n  " << line;
  if (static_cast<std::size_t>(count_) > first_.size()) out << "\n  ...";
  return out.str();
}

std::string describe(Status s) {
  std::string out = statusMessage(s.code);
  if (s.detail) out += std::string(" (") + s.detail + ")";
  return out;
}

std::int64_t fakeClockNs() {
  static std::int64_t now = 0;
  now += 1000;
  return now;
}

namespace {

bool finite(double v) { return std::isfinite(v); }

void checkMarker(const MarkerDetection& m, const Config& config, const ImageView& image,
                 const std::string& what, Violations& violations) {
  std::ostringstream why;
  // Pixel centres are at integer coordinates, so the image covers [-0.5, w - 0.5] x [-0.5, h - 0.5].
  const double lo = -0.5;
  const double hi_x = image.width - 0.5;
  const double hi_y = image.height - 0.5;
  for (int i = 0; i < 4; ++i) {
    const Point2 c = m.corners[i];
    if (!finite(c.x) || !finite(c.y)) {
      why << "corner " << i << " not finite; ";
    } else if (c.x < lo || c.x > hi_x || c.y < lo || c.y > hi_y) {
      why << "corner " << i << " (" << c.x << ", " << c.y << ") outside the image; ";
    }
    if (!finite(m.corner_sigma_px[i]) || m.corner_sigma_px[i] < 0.0) {
      why << "corner_sigma_px[" << i << "] = " << m.corner_sigma_px[i] << "; ";
    }
    for (double v : m.corner_cov_px2[i]) {
      if (!finite(v)) why << "corner_cov_px2[" << i << "] not finite; ";
    }
    if (m.corner_cov_px2[i][0] < 0.0 || m.corner_cov_px2[i][2] < 0.0) {
      why << "corner_cov_px2[" << i << "] has a negative variance; ";
    }
  }
  if (!finite(m.margin) || m.margin < 0.0 || m.margin > 1.0)
    why << "margin " << m.margin << " not in [0, 1]; ";
  if (m.corrected_bits < 0) why << "corrected_bits " << m.corrected_bits << "; ";
  if (m.kind == MarkerKind::kDictionary) {
    bool listed = false;
    for (int d = 0; d < config.params.dictionary_count; ++d)
      listed |= config.params.dictionaries[d] == m.dictionary;
    if (!listed) {
      why << "dictionary " << static_cast<int>(m.dictionary) << " not asked for; ";
    } else {
      const Dictionary& dict = dictionary(m.dictionary);
      if (m.id < 0 || m.id >= dict.marker_count) why << "id " << m.id << " not in " << dict.name << "; ";
      if (m.corrected_bits > dict.marker_size * dict.marker_size)
        why << "corrected_bits " << m.corrected_bits << "; ";
    }
  } else if (m.kind == MarkerKind::kDots) {
    if (!config.params.detect_dots) why << "a dot marker while dot markers are off; ";
    if (m.id < 1 || m.id > config.params.max_dots) why << "dot count " << m.id << " not in 1..max_dots; ";
    if (m.corrected_bits != 0) why << "dot marker with corrected_bits " << m.corrected_bits << "; ";
  } else {
    why << "unknown kind " << static_cast<int>(m.kind) << "; ";
  }
  if (!why.str().empty()) violations.add(what, why.str());
}

}  // namespace

Status detectAndCheck(Detector& det, const Config& config, const ImageView& image,
                      std::optional<StatusCode> expected, const std::string& what, Violations& violations,
                      Coverage* coverage) {
  const Status s = det.detect(image);
  const FixedVector<MarkerDetection>& markers = det.markers();
  const DetectorStats& stats = det.stats();
  const std::string where = config.name + " / " + what;

  if (expected && s.code != *expected) {
    violations.add(where, std::string("status ") + describe(s) + ", expected " + statusMessage(*expected));
  }
  if (!s.ok() && !markers.empty()) {
    violations.add(
        where, "failed (" + describe(s) + ") but reported " + std::to_string(markers.size()) + " markers");
  }
  if (markers.size() > static_cast<std::size_t>(config.limits.max_markers)) {
    violations.add(where, std::to_string(markers.size()) + " markers above max_markers");
  }
  if (markers.size() > static_cast<std::size_t>(config.limits.max_candidates)) {
    violations.add(where, std::to_string(markers.size()) + " markers from at most max_candidates candidates");
  }
  if (stats.contours < 0 || stats.small_regions_removed < 0 || stats.contours_abandoned < 0 ||
      stats.quads < 0 || stats.candidates_dropped < 0 || stats.markers_dropped < 0 ||
      stats.rejected_decode < 0) {
    violations.add(where, "a negative counter");
  }
  const DetectorTimings& t = det.timings();
  if (t.threshold_ns < 0 || t.contours_ns < 0 || t.quads_ns < 0 || t.decode_ns < 0 || t.refine_ns < 0 ||
      t.total_ns < 0) {
    violations.add(where, "a negative stage time");
  }
  if (s.ok()) {
    for (const MarkerDetection& m : markers) checkMarker(m, config, image, where, violations);
  }
  if (coverage) {
    ++coverage->calls;
    if (s.ok()) {
      ++coverage->ok_calls;
      coverage->markers += static_cast<std::int64_t>(markers.size());
      coverage->quads += stats.quads;
      coverage->contours += stats.contours;
      coverage->candidates_dropped += stats.candidates_dropped;
      coverage->markers_dropped += stats.markers_dropped;
      coverage->contours_abandoned += stats.contours_abandoned;
    }
  }
  return s;
}

bool initDetector(Detector& det, const Config& config, Violations& violations) {
  const Status s = det.init(config.limits, config.params, config.clock);
  if (s.ok()) return true;
  if (!config.may_be_rejected || s.code != StatusCode::kInvalidArgument) {
    violations.add(config.name, "init failed: " + describe(s));
  }
  return false;
}

std::vector<Config> sweepConfigs(int max_w, int max_h) {
  DetectorLimits limits;
  limits.max_width = max_w;
  limits.max_height = max_h;
  std::vector<Config> out;

  Config base{"6x6_250 default", limits, DetectorParams{}, nullptr, false};
  out.push_back(base);

  Config multi = base;
  multi.name = "4 dictionaries + dots";
  multi.params.dictionaries[0] = DictionaryId::DICT_4X4_50;
  multi.params.dictionaries[1] = DictionaryId::DICT_APRILTAG_36h11;
  multi.params.dictionaries[2] = DictionaryId::DICT_ARUCO_ORIGINAL;
  multi.params.dictionaries[3] = DictionaryId::DICT_7X7_1000;
  multi.params.dictionary_count = 4;
  multi.params.detect_dots = true;
  out.push_back(multi);

  Config april = base;
  april.name = "apriltag 16h5 + mip 36h12 without correction, tile 2, no refinement";
  april.params.dictionaries[0] = DictionaryId::DICT_APRILTAG_16h5;
  april.params.dictionaries[1] = DictionaryId::DICT_ARUCO_MIP_36h12;
  april.params.dictionary_count = 2;
  april.params.max_correction_bits = 0;
  april.params.threshold_tile_px = 2;
  april.params.refine_corners = false;
  out.push_back(april);

  Config loose = base;
  loose.name = "5x5_1000 + 36h10 with large correction, permissive filters, tile 32, dots";
  loose.params.dictionaries[0] = DictionaryId::DICT_5X5_1000;
  loose.params.dictionaries[1] = DictionaryId::DICT_APRILTAG_36h10;
  loose.params.dictionary_count = 2;
  loose.params.max_correction_bits = 64;
  loose.params.threshold_tile_px = 32;
  loose.params.min_contrast = 1;
  loose.params.min_region_px = 0;
  loose.params.min_side_px = 2.0;
  loose.params.min_perimeter_px = 8.0;
  loose.params.min_border_px = 0.0;
  loose.params.max_border_error_frac = 0.99;
  loose.params.detect_dots = true;
  loose.params.max_dots = 9;
  out.push_back(loose);

  Config dots_only = base;
  dots_only.name = "dots only, timed";
  dots_only.params.dictionary_count = 0;
  dots_only.params.detect_dots = true;
  dots_only.clock = fakeClockNs;
  dots_only.may_be_rejected = true;
  out.push_back(dots_only);
  return out;
}

std::vector<Config> tinyLimitConfigs(int max_w, int max_h) {
  std::vector<Config> out;
  for (int variant = 0; variant < 4; ++variant) {
    Config c;
    c.limits.max_width = max_w;
    c.limits.max_height = max_h;
    c.params.dictionaries[0] = DictionaryId::DICT_4X4_50;
    c.params.dictionaries[1] = DictionaryId::DICT_6X6_250;
    c.params.dictionary_count = 2;
    c.params.detect_dots = true;
    switch (variant) {
      case 0:
        c.name = "max_candidates 1";
        c.limits.max_candidates = 1;
        break;
      case 1:
        c.name = "max_markers 1";
        c.limits.max_markers = 1;
        break;
      case 2:
        c.name = "max_contour_points 16";
        c.limits.max_contour_points = 16;
        break;
      default:
        c.name = "all tiny";
        c.limits.max_candidates = 1;
        c.limits.max_markers = 1;
        c.limits.max_contour_points = 16;
        break;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace fidpose::robustness
