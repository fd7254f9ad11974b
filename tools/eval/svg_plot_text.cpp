// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "tools/eval/svg_plot_detail.hpp"

// The axis arithmetic and text helpers of svg_plot.hpp: tick positions, tick labels, XML escaping.

namespace fidpose::tools {

namespace detail {

// A range of zero (or numerically negligible) width becomes v ± 10% of |v|, or ±1 around zero.
void widenDegenerate(double& lo, double& hi) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo > 1e-9 * scale && hi > lo) return;
  const double centre = 0.5 * (lo + hi);
  const double half = centre == 0.0 ? 1.0 : 0.1 * std::abs(centre);
  lo = centre - half;
  hi = centre + half;
}

}  // namespace detail

using detail::widenDegenerate;

std::vector<double> niceTicks(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  widenDegenerate(lo, hi);
  const double span = hi - lo;
  if (!std::isfinite(span)) return {};
  const int k0 = static_cast<int>(std::floor(std::log10(span)));
  constexpr int kMultipliers[] = {1, 2, 5};
  // Steps from fine to coarse; the count nearest 6 within [4, 8] wins, ties going to the coarser step. A
  // range that no step fits (e.g. 6..22: 9 twos or 3 fives) takes the count nearest to [4, 8], ties going
  // to the finer step: 9 ticks say more than 3.
  int best_k = k0, best_m = 1;
  long long best_first = 0, best_last = -1;
  double best_score = INFINITY;
  for (int k = k0 - 2; k <= k0 + 1; ++k) {
    for (int m : kMultipliers) {
      const double step = m * std::pow(10.0, k);
      const auto first = static_cast<long long>(std::ceil(lo / step - 1e-9));
      const auto last = static_cast<long long>(std::floor(hi / step + 1e-9));
      const auto count = static_cast<double>(last - first + 1);
      const bool fits = count >= 4 && count <= 8;
      const double score = fits ? std::abs(count - 6.0) : 100.0 + std::max(4.0 - count, count - 8.0);
      if (score < best_score || (fits && score == best_score)) {
        best_score = score;
        best_k = k;
        best_m = m;
        best_first = first;
        best_last = last;
      }
    }
  }
  // i * m / 10^-k rather than i * (m * 10^k): the division by an exact power of ten rounds correctly,
  // so 0.6 comes out as 0.6 and not 0.6000000000000001.
  std::vector<double> ticks;
  const double power = std::pow(10.0, std::abs(best_k));
  for (long long i = best_first; i <= best_last; ++i) {
    const double units = static_cast<double>(i) * best_m;
    const double t = best_k < 0 ? units / power : units * power;
    ticks.push_back(t == 0.0 ? 0.0 : t);  // no negative zero
  }
  return ticks;
}

std::vector<std::string> tickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  if (ticks.empty()) return labels;
  double largest = 0.0;
  for (double t : ticks) largest = std::max(largest, std::abs(t));
  double step = ticks.size() > 1 ? std::abs(ticks[1] - ticks[0]) : largest;
  if (!(step > 0.0)) step = 1.0;
  // Decimals that write the step exactly (0.2 -> 1, 0.25 -> 2, 5e-7 -> 7): each label then has enough.
  int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-6)));
  while (decimals < 17) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * scaled) break;
    ++decimals;
  }
  const bool exponent = largest >= 1e6 || (largest > 0.0 && largest < 1e-3);
  char buf[64];
  for (double t : ticks) {
    std::string s;
    if (t == 0.0) {
      s = "0";
    } else if (exponent) {
      const int value_exp = static_cast<int>(std::floor(std::log10(std::abs(t)) + 1e-9));
      const int digits = std::clamp(value_exp + decimals + 1, 1, 17);
      std::snprintf(buf, sizeof buf, "%.*e", digits - 1, t);
      std::string text = buf;
      const size_t e = text.find('e');
      std::string mantissa = text.substr(0, e);
      if (mantissa.find('.') != std::string::npos) {
        while (mantissa.back() == '0') mantissa.pop_back();
        if (mantissa.back() == '.') mantissa.pop_back();
      }
      const int exp_value = std::atoi(text.c_str() + e + 1);
      s = mantissa + "e" + std::to_string(exp_value);
    } else {
      std::snprintf(buf, sizeof buf, "%.*f", decimals, t);
      s = buf;
      if (s.find('.') != std::string::npos) {
        while (s.back() == '0') s.pop_back();
        if (s.back() == '.') s.pop_back();
      }
      if (s == "-0") s = "0";
    }
    labels.push_back(s);
  }
  return labels;
}

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += c;
        }
    }
  }
  return out;
}

}  // namespace fidpose::tools
