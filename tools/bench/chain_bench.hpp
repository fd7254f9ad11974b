// SPDX-License-Identifier: Apache-2.0
#pragma once

// The imaging-chain section of `fidpose bench` (--chains): the honesty matrix of
// tools/common/chain/chain_trials.hpp (docs/imaging_chains.md). Per imaging condition and target (a single
// marker, a 2 x 3 board), fresh random poses formed by the independent image formation, and on the same
// frames fidpose's detector and pose with its covariance against OpenCV's detectMarkers (SUBPIX) +
// solvePnP with a covariance from its reprojection residuals: NEES, 95 % coverage, the corner sigma
// reported against the corner error, and the corner table by the marker's size in the image.

#include <string>
#include <vector>

#include "tools/common/chain/chain_trials.hpp"

namespace fidpose::tools {

/// What to run.
struct ChainBenchOptions {
  int poses = 60;        ///< random poses per cell
  int realisations = 3;  ///< noise realisations per pose
  std::string only;      ///< run only the conditions whose name holds this (empty: all)
  int jobs = 1;          ///< cells measured at once
};

/// One (condition, target) cell.
struct ChainBenchCell {
  std::string condition;
  bool board = false;
  ChainStats stats;
  /// The goal of issue 14 on this cell: mean NEES within 5.0-7.5 and 95 % coverage within 90-97 %.
  [[nodiscard]] bool honest() const;
  /// The corner sigma predicting the corner error: z_rms within 0.8-1.2.
  [[nodiscard]] bool cornersPredicted() const;
};

struct ChainBenchResult {
  int poses = 0;
  int realisations = 0;
  std::vector<ChainBenchCell> cells;  ///< conditions in chainConditions()'s order, single then board
  double seconds = 0.0;
  int jobs = 0;
};

/// Runs the cells (progress lines to stderr). Throws UsageError when `only` matches no condition.
ChainBenchResult runChainBench(const ChainBenchOptions& options);

/// The two tables (Markdown): the pose and corner table per cell with OpenCV's columns, the counts of
/// honest cells, then the corners by the marker's size in the image.
std::string chainBenchText(const ChainBenchResult& result);

/// JSON lines: one {"chain_row": ...} per cell, then {"chain_summary": ...}.
std::string chainBenchJson(const ChainBenchResult& result);

}  // namespace fidpose::tools
