// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/chain_bench.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {

bool ChainBenchCell::honest() const {
  const double nees = stats.score.meanNees();
  const double cov = stats.score.coverage95();
  return stats.score.estimated > 0 && nees >= 5.0 && nees <= 7.5 && cov >= 0.90 && cov <= 0.97;
}

bool ChainBenchCell::cornersPredicted() const {
  return stats.corners > 0 && stats.corner_z_rms >= 0.8 && stats.corner_z_rms <= 1.2;
}

ChainBenchResult runChainBench(const ChainBenchOptions& options) {
  ChainBenchResult result;
  result.poses = options.poses;
  result.realisations = options.realisations;
  for (const ChainCondition& c : chainConditions()) {
    if (!options.only.empty() && c.name.find(options.only) == std::string::npos) continue;
    for (const bool board : {false, true}) {
      ChainBenchCell cell;
      cell.condition = c.name;
      cell.board = board;
      result.cells.push_back(cell);
    }
  }
  if (result.cells.empty())
    throw UsageError("--only: no imaging condition's name holds '" + options.only + "'");
  const std::vector<ChainCondition> conditions = chainConditions();
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::mutex progress;
  const auto work = [&] {
    for (std::size_t i = next++; i < result.cells.size(); i = next++) {
      ChainBenchCell& cell = result.cells[i];
      for (const ChainCondition& c : conditions) {
        if (c.name != cell.condition) continue;
        cell.stats = runChainCase(cell.board, c, options.poses, options.realisations,
                                  chainCellSeed(c.name, cell.board), /*with_opencv=*/true);
      }
      const std::lock_guard<std::mutex> lock(progress);
      std::fprintf(stderr, "bench --chains: %s, %s: NEES %.2f, coverage %.1f %%\n", cell.condition.c_str(),
                   cell.board ? "board" : "single marker", cell.stats.score.meanNees(),
                   100.0 * cell.stats.score.coverage95());
    }
  };
  result.jobs = std::max(1, std::min(options.jobs, static_cast<int>(result.cells.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < result.jobs; ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

std::string cellNees(const PoseScore& s) {
  char buf[64];
  if (s.estimated == 0) return "-";
  if (s.meanNees() >= 100.0) {
    std::snprintf(buf, sizeof buf, "%.0f", s.meanNees());
  } else {
    std::snprintf(buf, sizeof buf, "%.2f", s.meanNees());
  }
  return buf;
}

}  // namespace

std::string chainBenchText(const ChainBenchResult& r) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Imaging chains (tools/common/chain, no code of src/sim): %d random poses x %d noise "
                "realisations per cell, %d cells in %.0f s on %d threads.\n"
                "fidpose: detector + pose with its covariance. OpenCV: detectMarkers (SUBPIX) + solvePnP "
                "(IPPE_SQUARE / ITERATIVE), covariance sigma^2 (J^T J)^-1 from its reprojection residuals.\n"
                "Honest: NEES 5.0-7.5 and 95 %% coverage 90-97 %%. z_rms: the corner error in units of "
                "the reported corner sigma (1 when the sigma predicts it).\n\n",
                r.poses, r.realisations, static_cast<int>(r.cells.size()), r.seconds, r.jobs);
  out += buf;
  out +=
      "| condition | target | est | NEES | cov95 | sig_rep px | err_act px | z_rms | OpenCV est | OpenCV "
      "NEES "
      "| OpenCV cov95 | OpenCV err px |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int honest = 0, predicted = 0, opencv_honest = 0;
  std::string previous;
  for (const ChainBenchCell& c : r.cells) {
    const ChainStats& s = c.stats;
    honest += c.honest() ? 1 : 0;
    predicted += c.cornersPredicted() ? 1 : 0;
    const double cv_nees = s.opencv.meanNees(), cv_cov = s.opencv.coverage95();
    opencv_honest +=
        s.opencv.estimated > 0 && cv_nees >= 5.0 && cv_nees <= 7.5 && cv_cov >= 0.90 && cv_cov <= 0.97;
    std::snprintf(buf, sizeof buf,
                  "| %s | %s | %d/%d | %s | %.1f %% | %.4f | %.4f | %.2f | %d/%d | %s | %.1f %% | %.3f |\n",
                  c.condition == previous ? "" : c.condition.c_str(), c.board ? "board" : "single",
                  s.score.estimated, s.trials, cellNees(s.score).c_str(), 100.0 * s.score.coverage95(),
                  s.reported_sigma_px, s.actual_error_px, s.corner_z_rms, s.opencv.estimated, s.trials,
                  cellNees(s.opencv).c_str(), 100.0 * cv_cov, s.opencv_error_px);
    out += buf;
    previous = c.condition;
  }
  std::snprintf(buf, sizeof buf,
                "\nhonest cells: fidpose %d of %d, OpenCV %d of %d; corner sigma predicting the error "
                "(z_rms 0.8-1.2): %d of %d\n",
                honest, static_cast<int>(r.cells.size()), opencv_honest, static_cast<int>(r.cells.size()),
                predicted, static_cast<int>(r.cells.size()));
  out += buf;

  out +=
      "\nThe corners by the marker's side in the image: reported sigma (RMS) / error (RMS), px, z_rms, "
      "the mean outward shift of the corners, px (corners)\n\n";
  out += "| condition | target | side < 30 px | 30-60 px | 60-120 px | > 120 px |\n";
  out += "|---|---|---|---|---|---|\n";
  previous.clear();
  for (const ChainBenchCell& c : r.cells) {
    std::string row = "| " + (c.condition == previous ? std::string() : c.condition) + " | " +
                      (c.board ? "board" : "single") + " |";
    for (const ChainCornerBin& b : c.stats.by_size) {
      if (b.corners == 0) {
        row += " - |";
        continue;
      }
      std::snprintf(buf, sizeof buf, " %.4f / %.4f, %.2f, %+.4f (%d) |", b.reportedRms(), b.actualRms(),
                    b.zRms(), b.outwardMean(), b.corners);
      row += buf;
    }
    out += row + "\n";
    previous = c.condition;
  }
  return out;
}

std::string chainBenchJson(const ChainBenchResult& r) {
  std::string out;
  int honest = 0, predicted = 0;
  for (const ChainBenchCell& c : r.cells) {
    const ChainStats& s = c.stats;
    honest += c.honest() ? 1 : 0;
    predicted += c.cornersPredicted() ? 1 : 0;
    JsonWriter w;
    w.beginObject().key("chain_row").beginObject();
    w.key("condition").string(c.condition).key("target").string(c.board ? "board" : "single");
    w.key("trials").number(s.trials).key("estimated").number(s.score.estimated);
    w.key("mean_nees").number(s.score.meanNees(), 4).key("coverage95").number(s.score.coverage95(), 4);
    w.key("honest").boolean(c.honest());
    w.key("reported_sigma_px").number(s.reported_sigma_px, 5).key("error_px").number(s.actual_error_px, 5);
    w.key("z_rms").number(s.corner_z_rms, 4).key("corners").number(s.corners);
    w.key("by_size").beginArray();
    for (const ChainCornerBin& b : s.by_size) {
      w.beginObject().key("corners").number(b.corners);
      w.key("reported_sigma_px").number(b.reportedRms(), 5).key("error_px").number(b.actualRms(), 5);
      w.key("z_rms").number(b.zRms(), 4).key("outward_px").number(b.outwardMean(), 5).endObject();
    }
    w.endArray();
    w.key("opencv_estimated")
        .number(s.opencv.estimated)
        .key("opencv_mean_nees")
        .number(s.opencv.meanNees(), 4);
    w.key("opencv_coverage95")
        .number(s.opencv.coverage95(), 4)
        .key("opencv_error_px")
        .number(s.opencv_error_px, 5);
    w.endObject().endObject();
    out += w.str() + '\n';
  }
  JsonWriter w;
  w.beginObject().key("chain_summary").beginObject();
  w.key("cells").number(static_cast<int>(r.cells.size())).key("honest").number(honest);
  w.key("corners_predicted").number(predicted).key("poses").number(r.poses);
  w.key("realisations").number(r.realisations).key("seconds").number(r.seconds, 1);
  w.endObject().endObject();
  out += w.str() + '\n';
  return out;
}

}  // namespace fidpose::tools
