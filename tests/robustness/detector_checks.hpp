// SPDX-License-Identifier: Apache-2.0
#pragma once

// What every detect() call must satisfy, whatever the image: the documented status, nothing reported on
// failure, counts within the limits, and every reported marker well formed and inside the image.
// Violations are collected (with the image's description) rather than asserted one by one, so that the
// thousands of calls stay fast and a failure report names the first offending images.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "detect/detector.hpp"
#include "image/image_view.hpp"

namespace fidpose::robustness {

/// A detector configuration under test.
struct Config {
  std::string name;
  DetectorLimits limits;
  DetectorParams params;
  MonotonicClockNs clock = nullptr;
  /// The header leaves open whether init accepts this configuration; if it refuses, with kInvalidArgument.
  bool may_be_rejected = false;
};

/// Collected violations of a test case.
class Violations {
 public:
  void add(const std::string& what, const std::string& why);
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] int count() const { return count_; }
  /// The first violations, one a line.
  [[nodiscard]] std::string report() const;

 private:
  std::vector<std::string> first_;
  int count_ = 0;
};

/// Initialises `det` with `config`. False when the configuration was rejected as it may be; a refusal of
/// a configuration that must be accepted, or one with another code, is added to `violations`.
bool initDetector(Detector& det, const Config& config, Violations& violations);

/// Counts over a test case, to show that its inputs reached the parts of the pipeline they aim at.
struct Coverage {
  std::int64_t calls = 0;
  std::int64_t ok_calls = 0;
  std::int64_t markers = 0;
  std::int64_t quads = 0;
  std::int64_t contours = 0;
  std::int64_t candidates_dropped = 0;
  std::int64_t markers_dropped = 0;
  std::int64_t contours_abandoned = 0;
};

/// Runs det.detect(image) and checks the result against `expected` (nullopt: any documented outcome,
/// i.e. success, or failure with nothing reported). Returns the status.
Status detectAndCheck(Detector& det, const Config& config, const ImageView& image,
                      std::optional<StatusCode> expected, const std::string& what, Violations& violations,
                      Coverage* coverage = nullptr);

/// The configurations the content tests sweep: several dictionaries, dot markers, threshold tiles,
/// correction settings, with or without refinement and clock, all with limits of `max_w` x `max_h`.
std::vector<Config> sweepConfigs(int max_w, int max_h);

/// Tiny limits: one candidate, one marker, short contours.
std::vector<Config> tinyLimitConfigs(int max_w, int max_h);

/// A fake monotonic clock that advances by 1 us per call.
std::int64_t fakeClockNs();

/// A short description of a status for messages.
std::string describe(Status s);

}  // namespace fidpose::robustness
