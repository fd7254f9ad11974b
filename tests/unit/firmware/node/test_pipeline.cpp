// SPDX-License-Identifier: Apache-2.0
// The pipeline end to end with a test frame source: frames reach the processor in order, the newest wins
// when processing falls behind (drops counted, the source's buffers never over-lent), no heap allocation
// per frame after start, and SIGTERM stops it cleanly.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "firmware/node/pipeline.hpp"
#include "firmware/node/stop_signals.hpp"
#include "support/alloc_counter.hpp"
#include "test_frame_source.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

// Reads the frame (a checksum of one row) and checks the order of the sequence numbers.
class CheckingProcessor : public FrameProcessor {
 public:
  explicit CheckingProcessor(int sleep_us = 0) : sleep_us_(sleep_us) {}
  void process(const platform::CapturedFrame& frame, const FrameTimes& times) override {
    if (!frame.image.valid() || times.t_popped_ns < frame.t_ready_ns) ++bad_frames;
    if (frames > 0 && frame.sequence <= last_sequence) ++out_of_order;
    last_sequence = frame.sequence;
    unsigned sum = 0;
    for (int x = 0; x < frame.image.width; ++x) sum += frame.image.at(x, frame.image.height / 2);
    checksum += sum;
    ++frames;
    if (sleep_us_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us_));
  }
  std::uint64_t frames = 0;
  std::uint64_t last_sequence = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t checksum = 0;

 private:
  int sleep_us_;
};

void waitFinished(const Pipeline& pipeline) {
  for (int k = 0; k < 60'000 && !pipeline.finished(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace

TEST_CASE("the pipeline refuses a ring that does not fit the buffers", "[firmware_node][pipeline]") {
  test::TestFrameSource source(64, 48, 4, 0.0);
  CheckingProcessor processor;
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 3;
  CHECK_FALSE(pipeline.init(config, &source, &processor, &stats).ok());
  config.ring_frames = 2;
  CHECK(pipeline.init(config, &source, &processor, &stats).ok());
}

TEST_CASE("every frame reaches the processor in order and the buffers come back",
          "[firmware_node][pipeline]") {
  test::TestFrameSource source(64, 48, 4, 0.0);
  CheckingProcessor processor;
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 2;
  config.max_frames = 500;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  stats.start(platform::monotonicNs());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  waitFinished(pipeline);
  pipeline.stop();
  CHECK(pipeline.finished());
  CHECK(processor.frames == 500);
  CHECK(pipeline.framesProcessed() == 500);
  CHECK(stats.frames_processed.load() == 500);
  CHECK(processor.out_of_order == 0);
  CHECK(processor.bad_frames == 0);
  CHECK(source.held() == 0);
  CHECK(source.badReleases() == 0);
  CHECK(source.overCapacity() == 0);
  CHECK(source.maxHeld() <= 3);
  CHECK(source.state() == platform::CaptureState::kClosed);
  CHECK(pipeline.framesCaptured() >= 500);
  const StatsWindow run = stats.runSummary(platform::monotonicNs());
  CHECK(run.frames == 500);
  CHECK(run.latency_p50_us >= 0);
  CHECK(run.latency_p99_us >= run.latency_p50_us);
}

TEST_CASE("the newest frame wins when processing falls behind", "[firmware_node][pipeline]") {
  test::TestFrameSource source(64, 48, 4, 4000.0);  // a camera at 4 kHz: faster than 1 frame per ms
  CheckingProcessor processor(1000);
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 2;
  config.max_frames = 50;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  waitFinished(pipeline);
  pipeline.stop();
  CHECK(processor.frames == 50);
  CHECK(processor.out_of_order == 0);
  CHECK(pipeline.ringDropped() > 0);
  CHECK(pipeline.framesDropped() == pipeline.ringDropped());
  // Frames captured = processed + dropped + the few left waiting at the stop.
  CHECK(pipeline.framesCaptured() >= 50 + pipeline.ringDropped());
  CHECK(pipeline.framesCaptured() <= 50 + pipeline.ringDropped() + 3);
  CHECK(source.held() == 0);
  CHECK(source.badReleases() == 0);
  CHECK(source.overCapacity() == 0);
  CHECK(source.maxHeld() <= 3);
}

TEST_CASE("a source that does not pace itself is read as fast as frames are processed",
          "[firmware_node][pipeline]") {
  test::TestFrameSource source(64, 48, 4, 0.0);  // unpaced: would hand out frames without end
  CheckingProcessor processor(200);
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 2;
  config.max_frames = 100;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  waitFinished(pipeline);
  pipeline.stop();
  CHECK(processor.frames == 100);
  CHECK(pipeline.ringDropped() == 0);
  CHECK(processor.last_sequence == 99);  // every frame, none skipped
  CHECK(pipeline.framesCaptured() <= 100 + 3);
  CHECK(source.held() == 0);
  CHECK(source.overCapacity() == 0);
}

TEST_CASE("no heap allocation per frame over 10000 frames after start", "[firmware_node][pipeline][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  test::TestFrameSource source(320, 240, 4, 0.0);
  CheckingProcessor processor;
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 2;
  config.max_frames = 10'000;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  std::uint64_t counted = 0;
  {
    const test::AllocationScope scope;
    waitFinished(pipeline);
    // A health window is taken off the frame path while frames run.
    const StatsWindow w = stats.takeWindow(platform::monotonicNs());
    CHECK(w.frames > 0);
    counted = scope.count();
  }
  pipeline.stop();
  CHECK(processor.frames == 10'000);
  CHECK(counted == 0);
}

TEST_CASE("SIGTERM stops the pipeline cleanly", "[firmware_node][pipeline][signal]") {
  REQUIRE(blockStopSignals());
  test::TestFrameSource source(64, 48, 4, 200.0);  // paced: the capture waits with a timeout
  CheckingProcessor processor;
  NodeStats stats;
  Pipeline pipeline;
  PipelineConfig config;
  config.ring_frames = 2;
  config.capture_timeout_ms = 5;
  REQUIRE(pipeline.init(config, &source, &processor, &stats).ok());
  std::string warnings;
  REQUIRE(pipeline.start(&warnings).ok());
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(getpid(), SIGTERM);
  });
  int sig = 0;
  for (int k = 0; k < 6000 && sig == 0; ++k) sig = waitStopSignal(10);
  pipeline.stop();
  sender.join();
  restoreSignalMask();
  CHECK(sig == SIGTERM);
  CHECK_FALSE(pipeline.running());
  CHECK(processor.frames > 0);
  CHECK(source.held() == 0);
  CHECK(source.badReleases() == 0);
  CHECK(source.state() == platform::CaptureState::kClosed);
}
