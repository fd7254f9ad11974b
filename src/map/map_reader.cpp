// SPDX-License-Identifier: Apache-2.0
// Reading the marker map format (marker_map_format.md): the schema on top of the YAML-subset cursor.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "map/map_yaml.hpp"
#include "map/yaml_cursor.hpp"

namespace fidpose {
namespace {

using map_yaml::Cursor;
using map_yaml::NumberList;
using map_yaml::Token;

constexpr std::size_t kMaxTextBytes = std::size_t{64} << 20;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

enum Field : int { kId, kDictionary, kDots, kSide, kT, kQ, kRpy, kCov, kFieldCount };
constexpr const char* kFieldNames[kFieldCount] = {"id",  "dictionary", "dots",    "side_m",
                                                  "t_m", "q_wxyz",     "rpy_deg", "cov"};

int fieldIndex(std::string_view name) {
  for (int f = 0; f < kFieldCount; ++f) {
    if (name == kFieldNames[f]) return f;
  }
  return -1;
}

// One entry of `markers` as read, before the schema check.
struct Draft {
  MapMarker marker;
  std::int64_t id = 0;
  std::int64_t dots = 0;
  double rpy_deg[3] = {0, 0, 0};
  int line_of[kFieldCount] = {};  // line where each field was given, 0 = absent
  int line = 0;                   // line of the entry's '-'
};

// A key copied into a NUL-terminated buffer for error messages.
struct KeyName {
  char text[24];
  explicit KeyName(std::string_view key) {
    const std::size_t n = key.size() < sizeof(text) - 1 ? key.size() : sizeof(text) - 1;
    std::memcpy(text, key.data(), n);
    text[n] = '\0';
  }
};

int clampToInt(std::int64_t v) {
  if (v < -1) return -1;
  if (v > 0x7fffffff) return 0x7fffffff;
  return static_cast<int>(v);
}

class Reader {
 public:
  Reader(std::string_view text, MarkerMap* map, MapParseError* error) : c_(text, error), map_(map) {}

  bool readDocument();

 private:
  bool readTopLevel(std::string_view key, int line);
  bool readString(const char* field, char* out, std::size_t capacity, std::size_t* length);
  bool readMarkers(int key_line);
  bool readFlowMarker(Draft* d);
  bool readBlockMarker(int column, Draft* d);
  bool readField(std::string_view key, int line, bool flow, Draft* d);
  bool finishMarker(Draft* d);

  Cursor c_;
  MarkerMap* map_;
  int top_line_[5] = {};  // lines of fidpose_map, name, version, frame, markers
  int marker_count_ = 0;
};

constexpr const char* kTopKeys[5] = {"fidpose_map", "name", "version", "frame", "markers"};

bool Reader::readDocument() {
  c_.skipBlankLines();
  if (c_.peek() == '-' && c_.peek(1) == '-' && c_.peek(2) == '-') {
    c_.skipChars(3);
    if (!c_.endOfLine("")) return false;
    c_.skipBlankLines();
  }
  if (c_.atEnd()) return c_.fail(StatusCode::kParseError, 0, "", "empty text: not a fidpose marker map");
  while (!c_.atEnd()) {
    int indent = 0;
    if (!c_.readIndent(&indent)) return false;
    const int line = c_.line();
    if (indent != 0 || c_.atDash()) {
      return c_.fail(StatusCode::kParseError, line, "", "expected a top-level key at the start of the line");
    }
    std::string_view key;
    if (!c_.readKey(&key)) return false;
    if (top_line_[0] == 0 && key != "fidpose_map") {
      return c_.fail(StatusCode::kParseError, line, KeyName(key).text,
                     "the first key must be 'fidpose_map: %d' (not a fidpose marker map?)",
                     kMarkerMapFormatVersion);
    }
    if (!readTopLevel(key, line)) return false;
    c_.skipBlankLines();
  }
  for (int k = 1; k < 5; ++k) {
    if (k != 3 && top_line_[k] == 0) {
      return c_.fail(StatusCode::kParseError, 0, kTopKeys[k], "missing required top-level key");
    }
  }
  return true;
}

bool Reader::readString(const char* field, char* out, std::size_t capacity, std::size_t* length) {
  Token t;
  if (!c_.readScalar(&t, false, field)) return false;
  if (t.text.empty() && !t.quoted) {
    return c_.fail(StatusCode::kParseError, t.line, field, "missing value (a string; \"\" for an empty one)");
  }
  return c_.decodeString(t, field, out, capacity, length) && c_.endOfLine(field);
}

bool Reader::readTopLevel(std::string_view key, int line) {
  int k = 0;
  while (k < 5 && key != kTopKeys[k]) ++k;
  if (k == 5) {
    return c_.fail(StatusCode::kParseError, line, KeyName(key).text,
                   "unknown top-level key (known: fidpose_map, name, version, frame, markers)");
  }
  if (top_line_[k] != 0) {
    return c_.fail(StatusCode::kParseError, line, kTopKeys[k], "given twice (first on line %d)",
                   top_line_[k]);
  }
  top_line_[k] = line;
  const char* field = kTopKeys[k];
  if (k == 0 || k == 2) {
    Token t;
    std::int64_t v = 0;
    if (!c_.readScalar(&t, false, field) || !c_.parseInteger(t, field, &v)) return false;
    if (k == 0 && v != kMarkerMapFormatVersion) {
      return c_.fail(StatusCode::kParseError, line, field,
                     "unsupported format version %lld (this reader knows %d)", static_cast<long long>(v),
                     kMarkerMapFormatVersion);
    }
    if (k == 2 && !map_->setVersion(v).ok()) {
      return c_.fail(StatusCode::kParseError, line, field, "must be a non-negative integer");
    }
    return c_.endOfLine(field);
  }
  if (k == 1 || k == 3) {
    char text[MarkerMap::kMaxFrameLength];
    std::size_t n = 0;
    const std::size_t cap = k == 1 ? MarkerMap::kMaxNameLength : MarkerMap::kMaxFrameLength;
    if (!readString(field, text, cap, &n)) return false;
    const std::string_view s(text, n);
    const Status st = k == 1 ? map_->setName(s) : map_->setFrame(s);
    if (!st.ok()) return c_.fail(StatusCode::kParseError, line, field, "%s", st.detail);
    return true;
  }
  // markers: a block sequence on the following lines, or [] for none.
  c_.skipSpaces();
  if (c_.peek() == '[') {
    NumberList empty;
    if (!c_.readNumberList(&empty, field)) return false;
    if (empty.count + empty.rows != 0) {
      return c_.fail(StatusCode::kParseError, line, field,
                     "write the markers as a block sequence ('- {...}' lines), or [] for none");
    }
    return c_.endOfLine(field);
  }
  if (!c_.endOfLine(field)) return false;
  return readMarkers(line);
}

bool Reader::readMarkers(int key_line) {
  int seq_indent = -1;
  for (;;) {
    c_.skipBlankLines();
    if (c_.atEnd()) break;
    const Cursor::Mark start = c_.mark();
    int indent = 0;
    if (!c_.readIndent(&indent)) return false;
    if (seq_indent < 0) {
      if (!c_.atDash()) break;
      seq_indent = indent;
    }
    if (indent < seq_indent || (indent == 0 && !c_.atDash())) {
      c_.reset(start);
      break;
    }
    if (indent != seq_indent || !c_.atDash()) {
      return c_.fail(StatusCode::kParseError, c_.line(), "markers",
                     "expected a marker entry '- ' in column %d", seq_indent + 1);
    }
    Draft d;
    d.line = c_.line();
    c_.setMarker(marker_count_);
    int column = 0;
    c_.consumeDash(indent, &column);
    if (c_.peek() == '{') {
      if (!readFlowMarker(&d) || !c_.endOfLine("")) return false;
    } else if (c_.peek() == '\n' || c_.peek() == '\r' || c_.atEnd() || c_.peek() == '#') {
      return c_.fail(StatusCode::kParseError, d.line, "",
                     "expected the marker's fields after '- ' on the same line");
    } else if (!readBlockMarker(column, &d)) {
      return false;
    }
    if (!finishMarker(&d)) return false;
    c_.setMarker(-1);
    ++marker_count_;
  }
  if (seq_indent < 0) {
    return c_.fail(StatusCode::kParseError, key_line, "markers",
                   "expected marker entries ('- {...}' lines below it), or [] for none");
  }
  return true;
}

bool Reader::readFlowMarker(Draft* d) {
  const int open_line = c_.line();
  c_.skipChars(1);  // '{'
  c_.skipFlowSpace();
  if (c_.peek() == '}') {
    c_.skipChars(1);
    return true;
  }
  for (;;) {
    c_.skipFlowSpace();
    const int line = c_.line();
    std::string_view key;
    if (!c_.readKey(&key) || !readField(key, line, true, d)) return false;
    c_.skipFlowSpace();
    const char ch = c_.peek();
    if (c_.atEnd())
      return c_.fail(StatusCode::kParseError, open_line, "", "unterminated '{' (no closing '}')");
    c_.skipChars(1);
    if (ch == '}') return true;
    if (ch != ',') {
      return c_.fail(StatusCode::kParseError, c_.line(), KeyName(key).text,
                     "expected ',' or '}' after the value");
    }
  }
}

bool Reader::readBlockMarker(int column, Draft* d) {
  for (;;) {
    const int line = c_.line();
    std::string_view key;
    if (!c_.readKey(&key) || !readField(key, line, false, d)) return false;
    if (!c_.endOfLine(KeyName(key).text)) return false;
    c_.skipBlankLines();
    if (c_.atEnd()) return true;
    const Cursor::Mark next = c_.mark();
    int indent = 0;
    if (!c_.readIndent(&indent)) return false;
    if (indent < column) {
      c_.reset(next);
      return true;
    }
    if (indent > column || c_.atDash()) {
      return c_.fail(StatusCode::kParseError, c_.line(), "",
                     "unexpected indentation (the marker's keys line up in column %d)", column + 1);
    }
  }
}

bool Reader::readField(std::string_view key, int line, bool flow, Draft* d) {
  const int f = fieldIndex(key);
  if (f < 0) {
    return c_.fail(StatusCode::kParseError, line, KeyName(key).text,
                   "unknown field (known: id, dictionary, dots, side_m, t_m, q_wxyz, rpy_deg, cov)");
  }
  const char* name = kFieldNames[f];
  if (d->line_of[f] != 0) {
    return c_.fail(StatusCode::kParseError, line, name, "given twice (first on line %d)", d->line_of[f]);
  }
  d->line_of[f] = line;
  Token t;
  if (f == kId || f == kDots || f == kDictionary || f == kSide) {
    if (!c_.readScalar(&t, flow, name)) return false;
  }
  NumberList list;
  switch (f) {
    case kId: return c_.parseInteger(t, name, &d->id);
    case kDots: return c_.parseInteger(t, name, &d->dots);
    case kSide: return c_.parseNumber(t, name, &d->marker.side_m);
    case kDictionary: {
      const Dictionary* dict = findDictionary(t.text);
      if (dict == nullptr) {
        return c_.fail(StatusCode::kParseError, t.line, name,
                       "unknown dictionary '%.*s' (names as OpenCV spells them, e.g. DICT_6X6_250)",
                       static_cast<int>(t.text.size() < 40 ? t.text.size() : 40), t.text.data());
      }
      d->marker.dictionary = dict->id;
      return true;
    }
    case kT:
    case kRpy:
      if (!c_.readNumberList(&list, name)) return false;
      if (list.count != 3 || list.rows != 0) {
        return c_.fail(StatusCode::kParseError, list.line, name, "must be a list of 3 numbers, [%s]",
                       f == kT ? "x, y, z] in metres" : "roll, pitch, yaw] in degrees");
      }
      if (f == kT) {
        d->marker.t_T_M = Eigen::Vector3d(list.values[0], list.values[1], list.values[2]);
      } else {
        std::memcpy(d->rpy_deg, list.values, sizeof(d->rpy_deg));
      }
      return true;
    case kQ:
      if (!c_.readNumberList(&list, name)) return false;
      if (list.count != 4 || list.rows != 0) {
        return c_.fail(StatusCode::kParseError, list.line, name, "must be a list of 4 numbers, [w, x, y, z]");
      }
      d->marker.q_T_M = Eigen::Quaterniond(list.values[0], list.values[1], list.values[2], list.values[3]);
      return true;
    case kCov:
      if (!c_.readNumberList(&list, name)) return false;
      if (list.count != 36 || list.ragged || (list.rows != 0 && list.rows != 6)) {
        return c_.fail(StatusCode::kParseError, list.line, name,
                       "must be 36 numbers, or 6 rows of 6, row-major");
      }
      for (int i = 0; i < 36; ++i) d->marker.cov_T_M(i / 6, i % 6) = list.values[i];
      d->marker.has_covariance = true;
      return true;
    default: return false;
  }
}

bool Reader::finishMarker(Draft* d) {
  MapMarker& m = d->marker;
  const auto missing = [&](int f, const char* hint) {
    return c_.fail(StatusCode::kParseError, d->line, kFieldNames[f], "missing required field%s", hint);
  };
  if (d->line_of[kDots] != 0) {
    if (d->line_of[kId] != 0) {
      return c_.fail(StatusCode::kParseError, d->line_of[kId], "id",
                     "not allowed for a dot marker (its id is its dot count, 'dots')");
    }
    if (d->line_of[kDictionary] != 0) {
      return c_.fail(StatusCode::kParseError, d->line_of[kDictionary], "dictionary",
                     "not allowed for a dot marker");
    }
    m.kind = MarkerKind::kDots;
    m.id = clampToInt(d->dots);
  } else {
    if (d->line_of[kDictionary] == 0) return missing(kDictionary, " (or 'dots' for a dot marker)");
    if (d->line_of[kId] == 0) return missing(kId, "");
    m.kind = MarkerKind::kDictionary;
    m.id = clampToInt(d->id);
  }
  if (d->line_of[kSide] == 0) return missing(kSide, "");
  if (d->line_of[kT] == 0) return missing(kT, "");
  if (d->line_of[kQ] != 0 && d->line_of[kRpy] != 0) {
    return c_.fail(StatusCode::kParseError, d->line_of[kRpy], "rpy_deg",
                   "give either q_wxyz or rpy_deg, not both");
  }
  if (d->line_of[kQ] == 0 && d->line_of[kRpy] == 0) return missing(kQ, " (or rpy_deg)");
  if (d->line_of[kRpy] != 0) {
    // Z-Y-X (yaw, pitch, roll) angles: R_T_M = Rz(yaw) * Ry(pitch) * Rx(roll).
    m.q_T_M = Eigen::AngleAxisd(d->rpy_deg[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(d->rpy_deg[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(d->rpy_deg[0] * kDegToRad, Eigen::Vector3d::UnitX());
  }

  const MarkerFault fault = checkMarker(m);
  if (!fault.ok()) {
    const int f = fieldIndex(fault.field);
    const int line = f >= 0 && d->line_of[f] != 0 ? d->line_of[f] : d->line;
    if (f == kId) {
      const Dictionary& dict = dictionary(m.dictionary);
      return c_.fail(StatusCode::kParseError, line, "id", "%lld is outside %s's ids 0..%d",
                     static_cast<long long>(d->id), dict.name, dict.marker_count - 1);
    }
    if (f == kDots) {
      return c_.fail(StatusCode::kParseError, line, "dots", "%lld: %s", static_cast<long long>(d->dots),
                     fault.reason);
    }
    if (f == kSide) {
      return c_.fail(StatusCode::kParseError, line, "side_m", "%s (got %g)", fault.reason, m.side_m);
    }
    return c_.fail(StatusCode::kParseError, line, fault.field, "%s", fault.reason);
  }
  const int previous = map_->find(m.kind, m.dictionary, m.id);
  if (previous >= 0) {
    if (m.kind == MarkerKind::kDots) {
      return c_.fail(StatusCode::kParseError, d->line_of[kDots], "dots",
                     "duplicate: a dot marker with %d dots is already markers[%d]", m.id, previous);
    }
    return c_.fail(StatusCode::kParseError, d->line_of[kId], "id",
                   "duplicate: %s id %d is already markers[%d]", dictionary(m.dictionary).name, m.id,
                   previous);
  }
  if (map_->size() >= map_->capacity()) {
    return c_.fail(StatusCode::kCapacityExceeded, d->line, "", "more markers than the map's capacity of %zu",
                   map_->capacity());
  }
  const Status s = map_->add(m);
  if (!s.ok()) return c_.fail(StatusCode::kParseError, d->line, "", "%s", s.detail);
  return true;
}

}  // namespace

MapParseError parseMarkerMap(std::string_view text, MarkerMap* map, MarkerMap* scratch) {
  MapParseError error;
  Cursor guard(text, &error);
  if (map == nullptr || scratch == nullptr || map == scratch || scratch->capacity() == 0) {
    guard.fail(StatusCode::kInvalidArgument, 0, "",
               "parseMarkerMap needs a map and a distinct initialised scratch map");
    return error;
  }
  if (text.size() > kMaxTextBytes) {
    guard.fail(StatusCode::kParseError, 0, "", "text larger than %zu bytes", kMaxTextBytes);
    return error;
  }
  scratch->clear();
  Reader reader(text, scratch, &error);
  if (reader.readDocument() && error.ok()) map->swap(*scratch);
  return error;
}

MapParseError parseMarkerMap(std::string_view text, MarkerMap* map) {
  MarkerMap scratch;
  const std::size_t capacity =
      map != nullptr && map->capacity() > 0 ? map->capacity() : MarkerMap::kDefaultCapacity;
  if (!scratch.init(capacity).ok()) {
    MapParseError error;
    Cursor(text, &error).fail(StatusCode::kInvalidArgument, 0, "", "cannot size a scratch map");
    return error;
  }
  return parseMarkerMap(text, map, &scratch);
}

}  // namespace fidpose
