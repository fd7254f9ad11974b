// SPDX-License-Identifier: Apache-2.0
// Writing the marker map format (marker_map_format.md).

#include <charconv>
#include <cstring>
#include <string>

#include "map/map_yaml.hpp"

namespace fidpose {
namespace {

// Appends to a caller's buffer; counts what does not fit so that the caller learns the needed size.
class Writer {
 public:
  Writer(char* out, std::size_t capacity) : out_(out), capacity_(capacity) {}

  void put(char c) {
    if (length_ + 1 < capacity_) out_[length_] = c;
    ++length_;
  }
  void put(std::string_view s) {
    for (const char c : s) put(c);
  }
  void integer(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    put(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
  }
  // The shortest decimal that reads back to the same double. An exponent form gets a ".0" before the
  // 'e' ("1.0e-08"), so that YAML 1.1 readers, which want a dot in a float, also see a number.
  void number(double v) {
    char buf[40];
    const auto r = std::to_chars(buf, buf + 32, v);
    const std::string_view s(buf, static_cast<std::size_t>(r.ptr - buf));
    const std::size_t e = s.find('e');
    if (e != std::string_view::npos && s.find('.') == std::string_view::npos) {
      put(s.substr(0, e));
      put(".0");
      put(s.substr(e));
    } else {
      put(s);
    }
  }
  void numbers(const double* v, int n) {
    put('[');
    for (int i = 0; i < n; ++i) {
      if (i > 0) put(", ");
      number(v[i]);
    }
    put(']');
  }
  void quoted(std::string_view s) {
    put('"');
    for (const char c : s) {
      if (c == '"' || c == '\\') put('\\');
      put(c);
    }
    put('"');
  }
  std::size_t finish() {
    if (capacity_ > 0) out_[length_ < capacity_ ? length_ : capacity_ - 1] = '\0';
    return length_;
  }

 private:
  char* out_;
  std::size_t capacity_;
  std::size_t length_ = 0;
};

// The fields of a marker up to the rotation, separated by `sep` (", " in a flow mapping, a newline and
// indentation in a block mapping).
void markerFields(const MapMarker& m, std::string_view sep, Writer& w) {
  if (m.kind == MarkerKind::kDots) {
    w.put("dots: ");
    w.integer(m.id);
  } else {
    w.put("id: ");
    w.integer(m.id);
    w.put(sep);
    w.put("dictionary: ");
    w.put(dictionary(m.dictionary).name);
  }
  w.put(sep);
  w.put("side_m: ");
  w.number(m.side_m);
  w.put(sep);
  w.put("t_m: ");
  w.numbers(m.t_T_M.data(), 3);
  w.put(sep);
  const double q[4] = {m.q_T_M.w(), m.q_T_M.x(), m.q_T_M.y(), m.q_T_M.z()};
  w.put("q_wxyz: ");
  w.numbers(q, 4);
}

}  // namespace

std::size_t writeMarkerMap(const MarkerMap& map, char* out, std::size_t capacity) {
  Writer w(out, capacity);
  w.put("# fidpose marker map\n");
  w.put("fidpose_map: ");
  w.integer(kMarkerMapFormatVersion);
  w.put("\nname: ");
  w.quoted(map.name());
  w.put("\nversion: ");
  w.integer(static_cast<long long>(map.version()));
  w.put("\nframe: ");
  w.quoted(map.frame());
  w.put('\n');
  if (map.empty()) {
    w.put("markers: []\n");
    return w.finish();
  }
  w.put("markers:\n");
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& m = map.marker(i);
    if (!m.has_covariance) {
      w.put("  - {");
      markerFields(m, ", ", w);
      w.put("}\n");
      continue;
    }
    // With a covariance: a block mapping, the matrix as 6 rows of 6.
    w.put("  - ");
    markerFields(m, "\n    ", w);
    w.put("\n    cov: [");
    for (int r = 0; r < 6; ++r) {
      if (r > 0) w.put(",\n          ");
      const Eigen::Matrix<double, 1, 6> row = m.cov_T_M.row(r);
      w.numbers(row.data(), 6);
    }
    w.put("]\n");
  }
  return w.finish();
}

std::string formatMarkerMap(const MarkerMap& map) {
  const std::size_t n = writeMarkerMap(map, nullptr, 0);
  std::string text(n + 1, '\0');
  writeMarkerMap(map, text.data(), text.size());
  text.resize(n);
  return text;
}

}  // namespace fidpose
