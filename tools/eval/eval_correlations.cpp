// SPDX-License-Identifier: Apache-2.0
// The influencing-parameter series of `fidpose eval` and their correlation table (eval_report.hpp).

#include "tools/eval/eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/eval/report_tables.hpp"

namespace fidpose::tools {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;

// The paper's parameters in its table's order: ASCII name, Markdown label, unit.
struct ParameterInfo {
  const char* name;
  const char* label;
  const char* unit;
};
constexpr ParameterInfo kParameters[] = {
    {"alpha", "α", "deg"},       {"beta", "β", "deg"},       {"alpha2", "α2", "deg"},
    {"alpha3", "α3", "deg"},     {"LongZ", "LongZ", "m"},    {"TransvX", "TransvX", "m"},
    {"DistBar", "DistBar", "m"}, {"Npoints", "Npoints", ""}, {"DistBC", "DistBC", "m"},
};
constexpr std::size_t kParameterCount = sizeof kParameters / sizeof kParameters[0];

// The value of parameter `index` (of kParameters) in report units; NaN when not available.
double parameterValue(const InfluencingParams& p, std::size_t index) {
  switch (index) {
    case 0: return p.alpha_rad * kDegPerRad;
    case 1: return p.beta_rad * kDegPerRad;
    case 2: return p.alpha2_rad ? *p.alpha2_rad * kDegPerRad : kNaN;
    case 3: return p.alpha3_rad ? *p.alpha3_rad * kDegPerRad : kNaN;
    case 4: return p.long_z_m;
    case 5: return p.transv_x_m;
    case 6: return p.dist_bar_m;
    case 7: return static_cast<double>(p.n_points);
    default: return p.dist_bc_m;
  }
}

const char* ordinal(std::size_t rank) {
  static const char* const kOrdinals[] = {"1st", "2nd", "3rd"};
  return rank < 3 ? kOrdinals[rank] : nullptr;
}

}  // namespace

std::vector<NamedSeries> influenceParameterSeries(const std::vector<FrameResult>& frames) {
  std::vector<NamedSeries> out;
  for (std::size_t k = 0; k < kParameterCount; ++k) {
    NamedSeries s{kParameters[k].name, {}};
    s.values.reserve(frames.size());
    for (const FrameResult& f : frames) {
      const bool available = f.has_estimate && f.influence.has_value();
      s.values.push_back(available ? parameterValue(*f.influence, k) : kNaN);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<NamedSeries> influenceQuantitySeries(const std::vector<FrameResult>& frames) {
  std::vector<NamedSeries> out{{"RE", {}}, {"RU", {}}, {"PE", {}}, {"PU", {}}};
  for (const FrameResult& f : frames) {
    const bool e = f.has_estimate;
    out[0].values.push_back(e ? f.errors.rotation_angle_rad * kDegPerRad : kNaN);
    out[1].values.push_back(e ? f.rotation_sigma_rad * kDegPerRad : kNaN);
    out[2].values.push_back(e ? f.errors.position_error_norm_m * 1e3 : kNaN);
    out[3].values.push_back(e ? f.position_sigma_m * 1e3 : kNaN);
  }
  return out;
}

std::optional<std::vector<CorrelationRow>> influenceCorrelations(const std::vector<FrameResult>& frames) {
  // r is unchanged by the units (a scale factor on x scales 1/x too), so report units serve.
  return correlationTable(influenceQuantitySeries(frames), influenceParameterSeries(frames));
}

std::string markdownParameterLabel(const CorrelationEntry& entry) {
  std::string label = entry.parameter;
  for (const ParameterInfo& p : kParameters) {
    if (entry.parameter == p.name) label = p.label;
  }
  return entry.inverse ? "1/" + label : label;
}

std::string influenceParameterUnit(const std::string& name) {
  for (const ParameterInfo& p : kParameters) {
    if (name == p.name) return p.unit;
  }
  return "";
}

std::string correlationMarkdown(const std::vector<CorrelationRow>& rows) {
  std::size_t columns = 0;
  for (const CorrelationRow& r : rows) columns = std::max(columns, r.entries.size());
  std::vector<std::string> header{"row"};
  for (std::size_t c = 0; c < columns; ++c) {
    header.push_back(ordinal(c) != nullptr ? ordinal(c) : std::to_string(c + 1) + "th");
  }
  MarkdownTable table(header, std::vector<ColumnAlign>(header.size(), ColumnAlign::kLeft));
  for (const CorrelationRow& r : rows) {
    std::vector<std::string> cells{r.quantity};
    for (const CorrelationEntry& e : r.entries) {
      cells.push_back(markdownParameterLabel(e) + " " + (e.r ? formatFixed(*e.r, 2) : std::string("n/a")));
    }
    table.addRow(cells);
  }
  return table.str();
}

std::string correlationsCsv(const std::vector<CorrelationRow>& rows) {
  CsvWriter csv({"quantity", "rank", "parameter", "r", "pairs"});
  bool any_r = false;
  for (const CorrelationRow& row : rows) {
    for (const CorrelationEntry& e : row.entries) any_r = any_r || e.r.has_value();
  }
  if (!any_r) return csv.str();  // no table was formed: a list of n/a would only say that at length
  for (const CorrelationRow& row : rows) {
    for (std::size_t i = 0; i < row.entries.size(); ++i) {
      const CorrelationEntry& e = row.entries[i];
      csv.text(row.quantity).integer(static_cast<long long>(i + 1)).text(e.label());
      if (e.r) {
        csv.number(*e.r);
      } else {
        csv.empty();
      }
      csv.integer(static_cast<long long>(e.pairs)).endRow();
    }
  }
  return csv.str();
}

}  // namespace fidpose::tools
