// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/eval_report.hpp"

#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/rotation_conversions.hpp"
#include "geometry/so3.hpp"
#include "tools/eval/report_tables.hpp"
#include "unit/tools/xml_check.hpp"

namespace fidpose::tools {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 30;
constexpr double kDegPerRad = 180.0 / M_PI;

bool withoutEstimate(int i) { return i == 3 || i == 17; }
double alphaOf(int i) { return 0.2 + 0.03 * i; }
// RE is exactly proportional to 1/alpha, so 1/alpha must lead the RE row with r = 1.
double rotationErrorOf(int i) { return 1e-3 / alphaOf(i); }
Eigen::Vector3d positionErrorOf(int i) {
  return {1e-3 * std::sin(0.7 * i), 0.5e-3 * std::cos(1.3 * i), 2e-3 * std::sin(0.3 * i + 1.0)};
}
// A fixed pseudo-random value in [0, 1) per (frame, salt): parameters unrelated to the errors.
double scrambled(int i, int salt) {
  const double v = std::sin(12.9898 * i + 78.233 * salt) * 43758.5453;
  return v - std::floor(v);
}

FrameResult syntheticFrame(int i) {
  FrameResult f;
  f.frame = i;
  f.image = "frame_" + std::to_string(i) + ".png";
  f.utime = 1000000LL + 66666LL * i;
  f.pose_index = i % 3;
  f.run = (i / 3) % 2;
  f.markers_visible = 6;
  f.markers_matched = 5;
  // A pose table: three nominal poses, visited in two runs.
  const int pose = f.pose_index;
  f.T_true = makePose(rotationFromEulerZyx({0.1, -0.2 + 0.1 * pose, 0.3}),
                      Eigen::Vector3d(0.05 * pose, 0.02, 1.0 + 0.2 * pose));
  if (withoutEstimate(i)) {
    f.failure = "too few markers";
    return f;
  }
  f.has_estimate = true;
  f.inliers = 4;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
  f.T_est = makePose(expSO3(rotationErrorOf(i) * axis) * f.T_true.linear(),
                     f.T_true.translation() + positionErrorOf(i));
  // Position sigmas 1, 0.5, 2 mm in every frame; rotation sigmas proportional to 1/alpha, so RU is too.
  const double rotation_scale = 0.5 / alphaOf(i);
  Vector6d variances;
  variances << 1e-6, 0.25e-6, 4e-6, 4e-6, 4e-6, 9e-6;
  variances.tail<3>() *= rotation_scale * rotation_scale;
  f.cov = variances.asDiagonal();
  f.errors = comparePoses(f.T_true, f.T_est);
  f.sigmas = propagateToReportedErrors(f.T_est, f.cov);
  f.check = checkCovariance(f.errors.error, f.cov);
  f.position_sigma_m = std::sqrt(f.cov.topLeftCorner<3, 3>().trace());
  f.rotation_sigma_rad = std::sqrt(f.cov.bottomRightCorner<3, 3>().trace());
  InfluencingParams p;
  p.alpha_rad = alphaOf(i);
  p.beta_rad = 0.1 + 0.5 * scrambled(i, 1);
  if (i % 2 == 0) p.alpha2_rad = 0.2 + scrambled(i, 2);  // rotation in half the frames only
  p.long_z_m = 0.05 + 0.1 * scrambled(i, 3);
  p.transv_x_m = 0.1 + 0.2 * scrambled(i, 4);
  p.dist_bar_m = 0.05 + 0.05 * scrambled(i, 5);
  p.n_points = 4 * (1 + static_cast<int>(5.0 * scrambled(i, 6)));
  p.dist_bc_m = 1.0 + 0.01 * i + 0.3 * scrambled(i, 7);
  f.influence = p;
  return f;
}

MonteCarloFrame syntheticMonteCarlo() {
  MonteCarloFrame m;
  m.frame = 5;
  m.realisations = 200;
  m.seconds = 12.5;
  std::mt19937 rng(20240611);
  std::normal_distribution<double> normal;
  Vector6d sigma;
  sigma << 1e-3, 0.5e-3, 2e-3, 2e-3, 2e-3, 3e-3;
  for (int k = 0; k < m.realisations; ++k) {
    ErrorSample s;
    for (int a = 0; a < 6; ++a) s.error[a] = sigma[a] * normal(rng);
    s.covariance = sigma.cwiseAbs2().asDiagonal();
    m.samples.push_back(s);
  }
  m.estimated = m.realisations;
  m.consistency = summarizeConsistency(m.samples);
  return m;
}

EvalReportInput syntheticInput() {
  EvalReportInput in;
  in.scene_name = "bench_table";
  in.target_name = "plate";
  in.truth_path = "seq/truth.jsonl";
  in.log_path = "seq/poses.jsonl";
  for (int i = 0; i < kFrames; ++i) in.frames.push_back(syntheticFrame(i));
  in.summary = summarise(in.frames);
  in.repeatability = repeatability(in.frames);
  in.monte_carlo.push_back(syntheticMonteCarlo());
  return in;
}

/// A fresh folder under the system's temporary folder, removed at the end of the scope.
struct TempFolder {
  explicit TempFolder(const std::string& name)
      : path(fs::temp_directory_path() / ("fidpose_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A CSV document as rows of fields (RFC 4180 quoting).
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

std::size_t columnOf(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  FAIL("no column " << name);
  return 0;
}

/// The row whose first field is `key`.
const std::vector<std::string>& rowOf(const std::vector<std::vector<std::string>>& rows,
                                      const std::string& key) {
  for (const auto& r : rows) {
    if (!r.empty() && r[0] == key) return r;
  }
  FAIL("no row " << key);
  return rows.front();
}

/// The line of `text` that starts with `prefix`; empty when there is none.
std::string lineStartingWith(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return {};
}

/// The trimmed cells of a Markdown table line.
std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  std::getline(s, cell, '|');  // before the first bar
  while (std::getline(s, cell, '|')) {
    const std::size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

}  // namespace

TEST_CASE("the correlation table ranks the exact inverse of alpha first for RE", "[eval_report]") {
  const EvalReportInput in = syntheticInput();
  const auto rows = influenceCorrelations(in.frames);
  REQUIRE(rows);
  REQUIRE(rows->size() == 4);
  CHECK((*rows)[0].quantity == "RE");
  CHECK((*rows)[1].quantity == "RU");
  CHECK((*rows)[2].quantity == "PE");
  CHECK((*rows)[3].quantity == "PU");
  const CorrelationEntry& ru = (*rows)[1].entries.at(0);
  CHECK(ru.label() == "1/alpha");
  REQUIRE(ru.r);
  CHECK(*ru.r == Approx(1.0).epsilon(1e-9));
  // PU is the same in every frame: no r with anything.
  for (const CorrelationEntry& e : (*rows)[3].entries) CHECK_FALSE(e.r);
  const CorrelationEntry& first = (*rows)[0].entries.at(0);
  CHECK(first.label() == "1/alpha");
  REQUIRE(first.r);
  CHECK(*first.r == Approx(1.0).epsilon(1e-9));
  CHECK(first.pairs == kFrames - 2);
  CHECK(markdownParameterLabel(first) == "1/α");
  // alpha2 only where the target rotates (even frames), alpha3 nowhere: no r, listed last.
  for (const CorrelationEntry& e : (*rows)[0].entries) {
    if (e.parameter == "alpha2") CHECK(e.pairs == 15);  // even frames 0..28, all estimated
  }
  CHECK((*rows)[0].entries.back().parameter == "alpha3");
  CHECK_FALSE((*rows)[0].entries.back().r);
}

TEST_CASE("the report folder holds the CSV files plots and Markdown with the expected values",
          "[eval_report]") {
  const EvalReportInput in = syntheticInput();
  TempFolder tmp("eval_report");
  const std::string report = writeEvalReport(in, tmp.path / "report");
  CHECK(fs::path(report) == tmp.path / "report" / "report.md");
  const fs::path dir = tmp.path / "report";
  for (const char* name :
       {"report.md", "frames.csv", "monte_carlo.csv", "correlations.csv", "repeatability.csv"}) {
    CHECK(fs::is_regular_file(dir / name));
  }

  SECTION("frames.csv has one row per frame and its values round-trip") {
    const auto rows = parseCsv(readAll(dir / "frames.csv"));
    REQUIRE(rows.size() == kFrames + 1);
    const auto& header = rows[0];
    CHECK(header.size() == 38);  // cov_problem among them
    CHECK(columnOf(header, "cov_problem") == columnOf(header, "inside_95") + 1);
    for (const auto& r : rows) CHECK(r.size() == header.size());
    const auto& f7 = rowOf(rows, "7");
    const double x7_mm = in.frames[7].errors.position_error_m.x() * 1e3;
    CHECK(std::strtod(f7[columnOf(header, "err_x_mm")].c_str(), nullptr) == x7_mm);
    CHECK(x7_mm == Approx(positionErrorOf(7).x() * 1e3).epsilon(1e-9));
    CHECK(std::strtod(f7[columnOf(header, "alpha_deg")].c_str(), nullptr) ==
          Approx(alphaOf(7) * kDegPerRad).epsilon(1e-12));
    CHECK(f7[columnOf(header, "alpha2_deg")].empty());  // odd frame: no rotation
    CHECK(f7[columnOf(header, "has_estimate")] == "1");
    CHECK(f7[columnOf(header, "cov_problem")].empty());
    const auto& f3 = rowOf(rows, "3");
    CHECK(f3[columnOf(header, "has_estimate")] == "0");
    CHECK(f3[columnOf(header, "failure")] == "too few markers");
    CHECK(f3[columnOf(header, "err_x_mm")].empty());
    CHECK(f3[columnOf(header, "nees")].empty());
  }

  SECTION("correlations.csv lists every parameter of each quantity by rank") {
    const auto rows = parseCsv(readAll(dir / "correlations.csv"));
    REQUIRE(rows.size() == 1 + 4 * 9);
    CHECK(rows[0] == std::vector<std::string>{"quantity", "rank", "parameter", "r", "pairs"});
    CHECK(rows[1][0] == "RE");
    CHECK(rows[1][1] == "1");
    CHECK(rows[1][2] == "1/alpha");
    CHECK(std::strtod(rows[1][3].c_str(), nullptr) == Approx(1.0).epsilon(1e-9));
    CHECK(rows[1][4] == std::to_string(kFrames - 2));
  }

  SECTION("monte_carlo.csv has six axes per frame and round-trips the actual std") {
    const auto rows = parseCsv(readAll(dir / "monte_carlo.csv"));
    REQUIRE(rows.size() == 7);
    const auto& header = rows[0];
    const auto& x = rows[1];
    CHECK(x[columnOf(header, "axis")] == "x");
    CHECK(std::strtod(x[columnOf(header, "std")].c_str(), nullptr) ==
          in.monte_carlo[0].consistency->error_std[0] * 1e3);
    CHECK(std::strtod(x[columnOf(header, "bias")].c_str(), nullptr) ==
          -in.monte_carlo[0].consistency->error_mean[0] * 1e3);
    const double ratio = std::strtod(x[columnOf(header, "std_over_sigma")].c_str(), nullptr);
    CHECK(ratio == Approx(1.0).margin(0.15));  // 200 draws of the sigma they are checked against
  }

  SECTION("repeatability.csv has one row per nominal pose with ISO figures and run ranges") {
    const auto rows = parseCsv(readAll(dir / "repeatability.csv"));
    REQUIRE(rows.size() == 4);
    const auto& header = rows[0];
    REQUIRE(in.repeatability.runs);
    for (int pose = 0; pose < 3; ++pose) {
      const auto& r = rows[static_cast<std::size_t>(pose) + 1];
      CHECK(r[0] == std::to_string(pose));
      CHECK(std::strtod(r[columnOf(header, "AP_P_mm")].c_str(), nullptr) ==
            in.repeatability.poses[static_cast<std::size_t>(pose)].iso.ap_p_m * 1e3);
      CHECK_FALSE(r[columnOf(header, "range_z_mm")].empty());
      // The commanded pose is the truth, so AP_x is the mean x error of the pose's frames.
      double sum = 0.0;
      int n = 0;
      for (int i = pose; i < kFrames; i += 3) {
        if (withoutEstimate(i)) continue;
        sum += positionErrorOf(i).x() * 1e3;
        ++n;
      }
      CHECK(r[columnOf(header, "n")] == std::to_string(n));
      CHECK(std::strtod(r[columnOf(header, "AP_x_mm")].c_str(), nullptr) == Approx(sum / n).margin(1e-9));
    }
  }

  SECTION("the Markdown holds the hand-computed summary and the correlation row") {
    const std::string md = readAll(dir / "report.md");
    CHECK(md.find("# fidpose eval: bench_table") == 0);
    double sum = 0.0, sum_sq = 0.0;
    int n = 0;
    for (int i = 0; i < kFrames; ++i) {
      if (withoutEstimate(i)) continue;
      const double x = positionErrorOf(i).x() * 1e3;
      sum += x;
      sum_sq += x * x;
      ++n;
    }
    const std::vector<std::string> x_row = cellsOf(lineStartingWith(md, "| position x"));
    REQUIRE(x_row.size() >= 8);
    CHECK(x_row[2] == std::to_string(n));
    CHECK(x_row[3] == formatSignificant(sum / n, 3));
    CHECK(x_row[5] == formatSignificant(std::sqrt(sum_sq / n), 3));
    CHECK(x_row[7] == formatSignificant(1.0, 3));  // sigma of x: 1 mm in every frame

    const std::vector<std::string> re_row = cellsOf(lineStartingWith(md, "| RE "));
    REQUIRE(re_row.size() == 10);
    CHECK(re_row[1] == "1/α 1.00");
    CHECK(re_row[9] == "α3 n/a");
    CHECK(cellsOf(lineStartingWith(md, "| RU "))[1] == "1/α 1.00");
    CHECK(cellsOf(lineStartingWith(md, "| PU "))[1] == "α n/a");
    CHECK(lineStartingWith(md, "| row ").find("| 9th") != std::string::npos);

    CHECK(md.find("Without an estimate: too few markers (2).") != std::string::npos);
    CHECK(md.find("### Monte Carlo frame 5") != std::string::npos);
    CHECK(md.find("### Run-to-run repeatability") != std::string::npos);
    CHECK(md.find("Not available") == std::string::npos);
    CHECK(md.find("![") != std::string::npos);
    CHECK(md.find("(plots/influence_alpha.svg)") != std::string::npos);
    CHECK(md.find("(plots/monte_carlo_frame5_xz.svg)") != std::string::npos);
  }

  SECTION("every plot is a well-formed SVG document and is linked from the report") {
    const std::string md = readAll(dir / "report.md");
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir / "plots")) {
      ++count;
      const std::string svg = readAll(entry.path());
      INFO(entry.path().string());
      CHECK(wellFormedProblem(svg).empty());
      CHECK(md.find("(plots/" + entry.path().filename().string() + ")") != std::string::npos);
    }
    CHECK(count == 2 + 9 + 1);  // errors, one per parameter, Monte Carlo
    const std::string position = readAll(dir / "plots" / "position_error.svg");
    CHECK(countOf(position, "class=\"plot-area\"") == 3);
    CHECK(countOf(readAll(dir / "plots" / "rotation_error.svg"), "class=\"plot-area\"") == 4);
  }
}

TEST_CASE("the terminal summary names the leading influences and the report path", "[eval_report]") {
  const EvalReportInput in = syntheticInput();
  const std::string text = evalSummaryText(in, "out/report.md");
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  CHECK(lines >= 8);
  CHECK(lines <= 15);
  CHECK(text.find("frames 30, with a pose 28") != std::string::npos);
  CHECK(text.find("strongest influences on RE: 1/alpha 1.00,") != std::string::npos);
  CHECK(text.find("strongest influences on PE: ") != std::string::npos);
  CHECK(text.find("Monte Carlo: 1 frame(s)") != std::string::npos);
  CHECK(text.find("report: out/report.md\n") != std::string::npos);
  CHECK(text.find("x " + formatSignificant(in.summary.position_mm[0]->rms, 3)) != std::string::npos);
}

TEST_CASE("a report without estimates or Monte Carlo is still written and says so", "[eval_report]") {
  EvalReportInput in;
  in.scene_name = "dark_room";
  for (int i = 0; i < 5; ++i) {
    FrameResult f;
    f.frame = i;
    f.image = "f" + std::to_string(i) + ".png";
    f.failure = i == 0 ? "no markers, too dark" : "no pose";
    in.frames.push_back(f);
  }
  in.summary = summarise(in.frames);
  in.repeatability = repeatability(in.frames);
  TempFolder tmp("eval_report_empty");
  const std::string report = writeEvalReport(in, tmp.path);
  const std::string md = readAll(report);
  CHECK(md.find("No frame has a pose estimate") != std::string::npos);
  CHECK(md.find("No consistency figures") != std::string::npos);
  CHECK(md.find("No Monte Carlo was run.") != std::string::npos);
  CHECK(md.find("No ISO 9283 figures") != std::string::npos);
  CHECK(md.find("Not available: needs every pose") != std::string::npos);
  CHECK(md.find("No correlation table") != std::string::npos);
  CHECK(md.find("No influence scatter plots") != std::string::npos);
  CHECK(md.find("No Monte Carlo scatter plot") != std::string::npos);

  const auto frames = parseCsv(readAll(tmp.path / "frames.csv"));
  REQUIRE(frames.size() == 6);
  CHECK(frames[1][columnOf(frames[0], "failure")] == "no markers, too dark");  // quoted field round-trips
  CHECK(parseCsv(readAll(tmp.path / "correlations.csv")).size() == 1);
  CHECK(parseCsv(readAll(tmp.path / "monte_carlo.csv")).size() == 1);
  CHECK(parseCsv(readAll(tmp.path / "repeatability.csv")).size() == 1);
  for (const char* plot : {"position_error.svg", "rotation_error.svg"}) {
    const std::string svg = readAll(tmp.path / "plots" / plot);
    CHECK(wellFormedProblem(svg).empty());
    CHECK(svg.find(">no data</text>") != std::string::npos);
  }
  const std::string text = evalSummaryText(in, report);
  CHECK(text.find("Monte Carlo: not run") != std::string::npos);
  CHECK(text.find("RMS position error [mm]:  x n/a") != std::string::npos);
}

TEST_CASE("the report says which noise model produced the covariances", "[eval_report]") {
  std::vector<FrameResult> frames(5);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].has_estimate = i != 4;
    frames[i].tone_gamma = 2.2;
    frames[i].variance_factor = std::array<double, 5>{1.0, 1.5, 3.5, 1.0, 9.0}[i];
  }
  NoiseModelSummary s = noiseModelSummary(frames);
  CHECK(s.estimates == 4);
  CHECK(s.recorded == 4);
  CHECK(s.tone_gammas == std::vector<double>{2.2});
  CHECK(s.scaled == 2);
  CHECK(s.median_factor == Approx(2.5));  // of 1.5 and 3.5; the frame without an estimate is not counted
  CHECK(s.max_factor == Approx(3.5));
  const std::string md = noiseModelText(s, true);
  CHECK(md.find("gamma 2.2") != std::string::npos);
  CHECK(md.find("failed at 95 % on 2 of 4 estimates") != std::string::npos);
  CHECK(md.find("median factor 2.50, largest 3.50") != std::string::npos);
  CHECK(noiseModelText(s, false).find("variance factor > 1 on 2 of 4 estimates") != std::string::npos);

  // A log that did not record it (NaN), in part or whole.
  frames[0].tone_gamma = std::numeric_limits<double>::quiet_NaN();
  s = noiseModelSummary(frames);
  CHECK(s.recorded == 3);
  CHECK(noiseModelText(s, true).find("Not recorded on 1 of 4 estimates") != std::string::npos);
  for (FrameResult& f : frames) f.variance_factor = std::numeric_limits<double>::quiet_NaN();
  CHECK(noiseModelText(noiseModelSummary(frames), true).find("do not record the noise model") !=
        std::string::npos);
}

}  // namespace fidpose::tools
