// SPDX-License-Identifier: Apache-2.0
#include "tools/demo/demo_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <system_error>

#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/image_io.hpp"
#include "tools/common/pipeline/host_detector.hpp"
#include "tools/common/pipeline/overlay.hpp"
#include "tools/common/pipeline/synthetic_frames.hpp"
#include "tools/demo/photo_check.hpp"

#ifndef FIDPOSE_DEMO_TESTDATA_DIR
#define FIDPOSE_DEMO_TESTDATA_DIR "tests/data"
#endif

namespace fidpose::tools {

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage = R"(usage: fidpose demo [--testdata DIR] [--out DIR]

Detects markers, with overlays, on the photographs DIR/real/*.jpg and on a rendered synthetic scene
(1280x960, 12 DICT_6X6_250 markers, noise sigma 2, blur sigma 0.6 px, fixed seed), and prints a summary:
per photograph the markers found and the comparison with DIR/real/expected.json (expected ids found,
unexpected detections, largest corner coordinate deviation against the stated tolerance); for the
synthetic scene recall, false positives and corner RMS against the exact truth.

  --testdata DIR  the test data (default: )" FIDPOSE_DEMO_TESTDATA_DIR R"()
  --out DIR       where the overlays go (default: out/demo)
  -h, --help      this text

Exit status 1 when a photograph does not match its expectation.
)";

constexpr std::uint64_t kSyntheticSeed = 20240611;

std::vector<LabelledQuad> toQuads(const std::vector<MarkerDetection>& markers) {
  std::vector<LabelledQuad> quads;
  for (const MarkerDetection& m : markers) {
    LabelledQuad q;
    q.id = m.id;
    std::copy(std::begin(m.corners), std::end(m.corners), q.corners.begin());
    quads.push_back(q);
  }
  return quads;
}

/// One detector per dictionary, created on first use.
class DetectorCache {
 public:
  HostDetector& get(DictionaryId id) {
    auto& slot = detectors_[id];
    if (!slot) {
      DetectorParams params;
      params.dictionaries[0] = id;
      params.dictionary_count = 1;
      slot = std::make_unique<HostDetector>(params);
    }
    return *slot;
  }

 private:
  std::map<DictionaryId, std::unique_ptr<HostDetector>> detectors_;
};

std::vector<fs::path> listPhotos(const fs::path& folder) {
  std::vector<fs::path> photos;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".jpg") photos.push_back(it->path());
  }
  if (ec) throw ToolError(folder.string() + ": cannot list folder (" + ec.message() + ")");
  std::sort(photos.begin(), photos.end());
  return photos;
}

/// Photographs: returns false when one does not match its expectation.
bool runPhotos(const fs::path& real_dir, const fs::path& out_dir, DetectorCache& detectors) {
  const std::vector<fs::path> photos = listPhotos(real_dir);
  if (photos.empty()) throw ToolError(real_dir.string() + ": no photographs (*.jpg)");
  PhotoExpectations expectations;
  const fs::path expected_path = real_dir / "expected.json";
  const bool have_expectations = fs::exists(expected_path);
  if (have_expectations) expectations = readPhotoExpectations(expected_path);

  bool all_passed = true;
  for (const fs::path& photo : photos) {
    const std::string name = photo.filename().string();
    const auto expected = expectations.images.find(name);
    const DictionaryId dict =
        expected != expectations.images.end() ? expected->second.dictionary : DictionaryId::DICT_6X6_250;
    const cv::Mat image = readImage(photo);
    const DetectionRun run = detectors.get(dict).detect(toGrey(image));
    cv::Mat overlay = toBgr(image);
    drawMarkers(overlay, run.markers);
    writeImage(out_dir / (photo.stem().string() + ".png"), overlay);

    std::printf("%-28s %dx%d  %s: %2zu markers in %6.2f ms", name.c_str(), image.cols, image.rows,
                dictionary(dict).name, run.markers.size(), run.time_ms);
    if (expected == expectations.images.end()) {
      std::printf("  (no expectation)\n");
      continue;
    }
    const PhotoCheck check = checkPhoto(expected->second, toQuads(run.markers), expectations.tolerance_px);
    std::printf("  expected ids %d/%d, unexpected %d, max corner deviation %.2f px (tolerance %.1f): %s\n",
                check.found_expected, check.expected, check.unexpected, check.max_coord_dev_px,
                expectations.tolerance_px, check.passed ? "ok" : "MISMATCH");
    all_passed = all_passed && check.passed;
  }
  return all_passed;
}

void runSynthetic(const fs::path& out_dir, DetectorCache& detectors) {
  SyntheticSpec spec;
  spec.width = 1280;
  spec.height = 960;
  spec.markers = 12;
  spec.dictionary = DictionaryId::DICT_6X6_250;
  spec.side_px_min = 30.0;
  spec.side_px_max = 220.0;
  SyntheticRenderer renderer;
  const SyntheticFrame frame = renderer.render(spec, kSyntheticSeed);
  const DetectionRun run = detectors.get(spec.dictionary).detect(frame.grey);
  const MatchScore score = matchToTruth(frame.truth, toQuads(run.markers));

  cv::Mat overlay = toBgr(frame.grey);
  std::vector<std::vector<cv::Point2d>> truth_quads;
  for (const LabelledQuad& t : frame.truth) {
    std::vector<cv::Point2d> quad;
    for (const Point2& p : t.corners) quad.emplace_back(p.x, p.y);
    truth_quads.push_back(quad);
  }
  drawMarkers(overlay, run.markers);
  drawTruthCorners(overlay, truth_quads);
  writeImage(out_dir / "synthetic_scene.png", overlay);

  std::printf(
      "%-28s %dx%d  %s: %2zu markers in %6.2f ms  recall %d/%d, false positives %d, corner RMS %.3f px"
      " (max %.3f)\n",
      "synthetic scene", spec.width, spec.height, dictionary(spec.dictionary).name, run.markers.size(),
      run.time_ms, score.matched, score.truth_markers, score.false_positives, score.cornerRmsPx(),
      score.max_corner_err);
}

int runDemo(const std::vector<std::string>& argv) {
  const ParsedArgs args(argv, {{"testdata", true}, {"out", true}});
  if (args.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional().front() + "'");
  const fs::path testdata = args.value("testdata").value_or(FIDPOSE_DEMO_TESTDATA_DIR);
  const fs::path out_dir = args.value("out").value_or("out/demo");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw ToolError(out_dir.string() + ": cannot create output folder (" + ec.message() + ")");

  DetectorCache detectors;
  const bool photos_ok = runPhotos(testdata / "real", out_dir, detectors);
  runSynthetic(out_dir, detectors);
  std::printf("overlays written to %s\n", out_dir.string().c_str());
  return photos_ok ? 0 : 1;
}

}  // namespace

const Subcommand& demoSubcommand() {
  static const Subcommand command{
      "demo", "detection with overlays on the shared photographs and a synthetic scene", kUsage, &runDemo};
  return command;
}

}  // namespace fidpose::tools
