// SPDX-License-Identifier: Apache-2.0
// The marker detector (detect/detector.hpp) on arbitrary small images: never crashes, never reads
// outside the image, and the corners it reports lie inside it (min_border_px from its edge). The input:
// width and height (1..64 each), row padding (0..7), a mode byte (dictionary, dot markers, corner
// refinement, region of interest), the region (4 bytes), then the pixels (rows of `stride` bytes;
// missing bytes are mid-grey).
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "detect/detector.hpp"
#include "fuzz_input.hpp"

namespace {

constexpr int kMaxSide = 64;

/// One initialised detector per combination of the mode byte's choices, made on first use.
fidpose::Detector& detectorFor(int dictionary, bool dots, bool refine) {
  static std::map<int, std::unique_ptr<fidpose::Detector>> detectors;
  const int key = dictionary * 4 + (dots ? 2 : 0) + (refine ? 1 : 0);
  std::unique_ptr<fidpose::Detector>& det = detectors[key];
  if (!det) {
    fidpose::DetectorLimits limits;
    limits.max_width = kMaxSide;
    limits.max_height = kMaxSide;
    limits.max_candidates = 64;
    limits.max_markers = 16;
    limits.max_contour_points = 1024;
    fidpose::DetectorParams params;
    params.dictionaries[0] = static_cast<fidpose::DictionaryId>(dictionary);
    params.detect_dots = dots;
    params.refine_corners = refine;
    det = std::make_unique<fidpose::Detector>();
    FUZZ_CHECK(det->init(limits, params).ok());
  }
  return *det;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  fuzz::FuzzInput in(data, size);
  const int width = in.range(1, kMaxSide);
  const int height = in.range(1, kMaxSide);
  const int stride = width + in.range(0, 7);
  const int mode = in.byte();
  PixelRect roi;
  roi.x0 = in.range(-8, kMaxSide);
  roi.y0 = in.range(-8, kMaxSide);
  roi.width = in.range(-8, kMaxSide + 8);
  roi.height = in.range(-8, kMaxSide + 8);
  // The pixels in a buffer of exactly stride * height bytes, so that ASan sees any read past it.
  const std::span<const std::uint8_t> rest = in.rest();
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(stride) * static_cast<std::size_t>(height), 128);
  std::copy_n(rest.begin(), std::min(rest.size(), pixels.size()), pixels.begin());

  Detector& det = detectorFor((mode & 0x1F) % kDictionaryCount, (mode & 0x20) != 0, (mode & 0x40) == 0);
  const ImageView view{pixels.data(), width, height, stride};
  const Status status = (mode & 0x80) != 0 ? det.detect(view, roi) : det.detect(view);
  FUZZ_CHECK(status.ok());
  for (const MarkerDetection& m : det.markers()) {
    for (const Point2& c : m.corners) {
      FUZZ_CHECK(std::isfinite(c.x) && std::isfinite(c.y));
      // The quad filter's bound (DetectorParams::min_border_px, 1 px by default), refined corners included.
      FUZZ_CHECK(c.x >= 1.0 && c.x <= width - 2.0 && c.y >= 1.0 && c.y <= height - 2.0);
    }
  }
  return 0;
}
