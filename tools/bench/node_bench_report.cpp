// SPDX-License-Identifier: Apache-2.0
// The report of `fidpose bench --node`: Markdown tables, readable on a terminal as they are.
#include <cmath>
#include <cstdio>
#include <string>

#include "tools/bench/node_bench.hpp"

namespace fidpose::tools {

namespace {

std::string resolutionName(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

const NodeRunRow* findRun(const NodeBenchResult& result, int width, int height, NodeSearchMode mode) {
  for (const NodeRunRow& r : result.runs) {
    if (r.width == width && r.height == height && r.mode == mode && r.ran) return &r;
  }
  return nullptr;
}

/// "a / b" with two decimals, "-" when b is not measured.
std::string ratioText(double a, const NodeRunRow* run, double NodeRunRow::*field) {
  if (run == nullptr || !(run->*field > 0.0)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", a / (run->*field));
  return buf;
}

std::string nodeTable(const NodeBenchResult& result) {
  std::string out =
      "| resolution | mode | fidpose fps | p50 us | p99 us | CPU us/frame | frames | drops | note |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  char line[1024];
  for (const NodeRunRow& r : result.runs) {
    if (r.ran) {
      std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.0f | %.0f | %.1f | %llu | %llu | %s |\n",
                    resolutionName(r.width, r.height).c_str(), nodeSearchModeName(r.mode), r.fps,
                    r.latency_p50_us, r.latency_p99_us, r.cpu_us_per_frame,
                    static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.drops),
                    r.note.c_str());
    } else {
      std::snprintf(line, sizeof line, "| %s | %s | - | - | - | - | - | - | not measured: %s |\n",
                    resolutionName(r.width, r.height).c_str(), nodeSearchModeName(r.mode), r.note.c_str());
    }
    out += line;
  }
  return out;
}

std::string baselineTable(const NodeBenchResult& result) {
  std::string out =
      "| resolution | baseline | frames | calls | markers/frame | poses | p50 us | p99 us | CPU us/frame | "
      "fps "
      "| x trk | x full | cpu x trk | cpu x full |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const BaselineRow& b : result.baselines) {
    const NodeRunRow* tracking = findRun(result, b.width, b.height, NodeSearchMode::kTracking);
    const NodeRunRow* full = findRun(result, b.width, b.height, NodeSearchMode::kFullFrame);
    std::snprintf(
        line, sizeof line,
        "| %s | %s | %s, %d | %d | %.1f | %.0f %% | %.0f | %.0f | %.1f | %.1f | %s | %s | %s | %s |\n",
        resolutionName(b.width, b.height).c_str(), b.method.c_str(), b.frames_from.c_str(), b.frames,
        b.samples, b.markers_per_frame, 100.0 * b.poses_fraction, b.p50_us, b.p99_us, b.cpu_us_per_frame,
        b.fps, ratioText(b.p50_us, tracking, &NodeRunRow::latency_p50_us).c_str(),
        ratioText(b.p50_us, full, &NodeRunRow::latency_p50_us).c_str(),
        ratioText(b.cpu_us_per_frame, tracking, &NodeRunRow::cpu_us_per_frame).c_str(),
        ratioText(b.cpu_us_per_frame, full, &NodeRunRow::cpu_us_per_frame).c_str());
    out += line;
  }
  return out;
}

}  // namespace

std::string nodeBenchText(const NodeBenchResult& result) {
  std::string out = "# fidpose bench --node\n\n";
  char head[512];
  std::snprintf(head, sizeof head,
                "node `%s`, %d frames per run, core %d, 12 markers (3 x 4 board, DICT_6X6_250), %d frames "
                "prerendered\n\n",
                result.node_binary.c_str(), result.frames, result.cpu, result.prerender_frames);
  out += head;
  out += "## fidpose-node, frame ready to pose published\n\n" + nodeTable(result);
  out += "\n## Baselines on the same frames, one core\n\n" + baselineTable(result);
  out += "\n## Notes\n\n";
  for (const std::string& note : result.notes) out += "- " + note + "\n";
  out += "\n## Targets of the issue at 1280x960\n\n";
  char line[256];
  for (const BenchTarget& t : result.targets) {
    if (std::isnan(t.measured)) {
      std::snprintf(line, sizeof line, "- %s: not measured: FAILS\n", t.what.c_str());
    } else {
      std::snprintf(line, sizeof line, "- %s: %.1f (limit %.0f): %s\n", t.what.c_str(), t.measured, t.limit,
                    t.holds ? "holds" : "FAILS");
    }
    out += line;
  }
  const NodeRunRow* tracking = findRun(result, 1280, 960, NodeSearchMode::kTracking);
  const NodeRunRow* full = findRun(result, 1280, 960, NodeSearchMode::kFullFrame);
  if (tracking != nullptr || full != nullptr) {
    std::snprintf(line, sizeof line, "- CPU time per frame (reported): tracking %s us, full-frame %s us\n",
                  tracking != nullptr
                      ? std::to_string(static_cast<int>(std::lround(tracking->cpu_us_per_frame))).c_str()
                      : "-",
                  full != nullptr
                      ? std::to_string(static_cast<int>(std::lround(full->cpu_us_per_frame))).c_str()
                      : "-");
    out += line;
  }
  return out;
}

}  // namespace fidpose::tools
