// SPDX-License-Identifier: Apache-2.0
// fidpose's own detector as a benchmark entry.
#include <algorithm>

#include "tools/bench/bench_detector.hpp"
#include "tools/common/pipeline/host_detector.hpp"

namespace fidpose::tools {

namespace {

class FidposeRunner final : public BenchDetector {
 public:
  FidposeRunner() : detector_(params()) {}

  [[nodiscard]] std::string name() const override { return "fidpose"; }

  TimedDetections detect(const cv::Mat& grey) override {
    const DetectionRun run = detector_.detect(grey);
    TimedDetections out;
    out.time_ms = run.time_ms;
    for (const MarkerDetection& m : run.markers) {
      LabelledQuad quad;
      quad.id = m.id;
      std::copy(std::begin(m.corners), std::end(m.corners), quad.corners.begin());
      out.markers.push_back(quad);
    }
    return out;
  }

 private:
  static DetectorParams params() {
    DetectorParams p;
    p.dictionaries[0] = DictionaryId::DICT_APRILTAG_36h11;
    p.dictionary_count = 1;
    return p;
  }

  HostDetector detector_;
};

}  // namespace

std::unique_ptr<BenchDetector> makeFidposeBenchDetector() { return std::make_unique<FidposeRunner>(); }

}  // namespace fidpose::tools
