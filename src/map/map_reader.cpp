// SPDX-License-Identifier: Apache-2.0
// Reading the marker map format (marker_map_format.md): its schema over the project's YAML tree
// (text/yaml.hpp) and field reader (text/fields.hpp).

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <string_view>

#include "map/map_yaml.hpp"
#include "text/fields.hpp"
#include "text/yaml.hpp"

namespace fidpose {
namespace {

constexpr std::size_t kMaxTextBytes = std::size_t{64} << 20;
// The most YAML values (keys included) a marker entry can hold is 68 (a coded marker with a covariance in
// rows); with room, this bounds the tree a text may build for the map's capacity.
constexpr std::size_t kValuesPerMarker = 80;
constexpr std::size_t kValuesOutsideMarkers = 64;
constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string printed(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printed(const char* format, ...) {
  char buf[ParseError::kMessageCapacity];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

/// "must be <expected>, not <what the node holds>", naming a quoted scalar as such: a number in quotes is
/// a string.
std::string refusal(const YamlNode& node, std::string_view expected) {
  const std::string what = node.isScalar() && node.quoted ? "a quoted string" : shownValue(node);
  return "must be " + std::string(expected) + ", not " + what;
}

int clampToInt(std::int64_t v) {
  if (v < -1) return -1;
  if (v > 0x7fffffff) return 0x7fffffff;
  return static_cast<int>(v);
}

/// One entry of `markers` as read, before the schema check.
struct Draft {
  MapMarker marker;
  std::int64_t id = 0;
  std::int64_t dots = 0;
  double rpy_deg[3] = {0, 0, 0};
};

/// Reads the document into a map; the first error goes to the ParseError shared with every Fields.
class MapReader {
 public:
  MapReader(MarkerMap* map, ParseError* error) : map_(map), error_(error) {}

  void read(const YamlNode& root);

 private:
  bool failAtKey(const YamlEntry& entry, const std::string& message);
  bool readFormat(Fields& doc);
  bool readVersion(Fields& doc);
  bool readText(Fields& doc, std::string_view key, std::size_t max_bytes);
  bool readMarkers(Fields& doc, const YamlEntry& entry);
  bool readMarker(const YamlNode& item, const std::string& path);
  bool readField(Fields& fields, std::string_view key, Draft* d);
  bool readCovariance(Fields& fields, MapMarker* m);
  bool finishMarker(Fields& fields, Draft* d);

  MarkerMap* map_;
  ParseError* error_;
};

/// An integer of any size (the schema checks its range after).
bool readInteger(Fields& fields, std::string_view key, std::int64_t* out) {
  const YamlNode* node = fields.value(key);
  if (!fields.ok() || node == nullptr) return fields.ok();
  if (scalarToInt(*node, out)) return true;
  return fields.failAt(*node, fields.pathOf(key), refusal(*node, "an integer"));
}

/// A finite number (the schema checks its range after).
bool readNumber(Fields& fields, std::string_view key, double* out) {
  const YamlNode* node = fields.value(key);
  if (!fields.ok() || node == nullptr) return fields.ok();
  if (scalarToDouble(*node, out)) return true;
  return fields.failAt(*node, fields.pathOf(key), refusal(*node, "a finite number"));
}

void MapReader::read(const YamlNode& root) {
  if (root.isNull()) {
    *error_ = ParseError::failure(StatusCode::kParseError, 0, 0, {}, "empty text: not a fidpose marker map");
    return;
  }
  Fields doc(&root, "", error_);
  if (!doc.ok()) return;
  if (root.entries.empty() || root.entries.front().key != "fidpose_map") {
    const std::string first = printed("the first key must be 'fidpose_map: %d' (not a fidpose marker map?)",
                                      kMarkerMapFormatVersion);
    if (root.entries.empty()) {
      doc.fail("", first);
    } else {
      failAtKey(root.entries.front(), first);
    }
    return;
  }
  if (!doc.allowKeys({"fidpose_map", "name", "version", "frame", "markers"})) return;
  for (const YamlEntry& entry : root.entries) {
    const std::string_view key = entry.key;
    const bool read = key == "fidpose_map" ? readFormat(doc)
                      : key == "version"   ? readVersion(doc)
                      : key == "name"      ? readText(doc, key, MarkerMap::kMaxNameLength)
                      : key == "frame"     ? readText(doc, key, MarkerMap::kMaxFrameLength)
                                           : readMarkers(doc, entry);
    if (!read) return;
  }
  for (const char* key : {"name", "version", "markers"}) {
    if (!doc.has(key)) {
      *error_ = ParseError::failure(StatusCode::kParseError, 0, 0, key, "missing required top-level key");
      return;
    }
  }
}

bool MapReader::failAtKey(const YamlEntry& entry, const std::string& message) {
  if (error_->ok()) {
    *error_ = ParseError::failure(StatusCode::kParseError, entry.line, entry.column, entry.key, "%s",
                                  message.c_str());
  }
  return false;
}

bool MapReader::readFormat(Fields& doc) {
  std::int64_t format = 0;
  if (!readInteger(doc, "fidpose_map", &format)) return false;
  if (format == kMarkerMapFormatVersion) return true;
  return doc.fail("fidpose_map", printed("unsupported format version %lld (this reader knows %d)",
                                         static_cast<long long>(format), kMarkerMapFormatVersion));
}

bool MapReader::readVersion(Fields& doc) {
  const YamlNode& node = *doc.value("version");
  std::int64_t version = -1;
  if (!scalarToInt(node, &version) || !map_->setVersion(version).ok()) {
    return doc.failAt(node, "version", refusal(node, "a non-negative integer"));
  }
  return true;
}

bool MapReader::readText(Fields& doc, std::string_view key, std::size_t max_bytes) {
  const YamlEntry& entry = *doc.node()->findEntry(key);
  if (entry.value.isNull()) return failAtKey(entry, "missing value (a string; \"\" for an empty one)");
  std::string text;
  if (!doc.text(key, &text)) return false;
  if (text.size() > max_bytes) return doc.fail(key, printed("longer than %zu bytes", max_bytes));
  const Status set = key == "name" ? map_->setName(text) : map_->setFrame(text);
  return set.ok() || doc.fail(key, set.detail);
}

bool MapReader::readMarkers(Fields& doc, const YamlEntry& entry) {
  const YamlNode& list = entry.value;
  if (list.isNull())
    return failAtKey(entry, "expected marker entries ('- {...}' lines below it), or [] for none");
  if (!list.isSequence()) {
    return doc.failAt(list, "markers",
                      refusal(list, "a sequence of marker entries ('- {...}' lines), or []"));
  }
  for (std::size_t i = 0; i < list.items.size(); ++i) {
    if (!readMarker(list.items[i], indexPath("markers", i))) return false;
  }
  return true;
}

bool MapReader::readMarker(const YamlNode& item, const std::string& path) {
  Fields fields(&item, path, error_);
  if (!fields.ok()) return false;
  if (!fields.present()) return fields.failAt(item, path, "an empty marker entry (its fields are missing)");
  if (!fields.allowKeys({"id", "dictionary", "dots", "side_m", "t_m", "q_wxyz", "rpy_deg", "cov"}))
    return false;
  Draft d;
  for (const YamlEntry& entry : item.entries) {
    if (!readField(fields, entry.key, &d)) return false;
  }
  return finishMarker(fields, &d);
}

bool MapReader::readField(Fields& fields, std::string_view key, Draft* d) {
  MapMarker& m = d->marker;
  if (key == "id") return readInteger(fields, key, &d->id);
  if (key == "dots") return readInteger(fields, key, &d->dots);
  if (key == "side_m") {
    if (!readNumber(fields, key, &m.side_m)) return false;
    if (m.side_m <= kMaxMapMarkerSideM) return true;  // the lower bound is checkMarker's, in finishMarker
    return fields.fail(key, printed("must be at most %g m, not %s", kMaxMapMarkerSideM,
                                    shownValue(*fields.value(key)).c_str()));
  }
  if (key == "t_m") {
    if (!fields.numbers(key, m.t_T_M.data(), 3, 3)) return false;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(m.t_T_M[i]) <= kMaxMapPositionM) continue;
      const YamlNode& item = fields.value(key)->items[static_cast<std::size_t>(i)];
      return fields.failAt(
          item, indexPath(fields.pathOf(key), static_cast<std::size_t>(i)),
          printed("must be within +-%g m, not %s", kMaxMapPositionM, shownValue(item).c_str()));
    }
    return true;
  }
  if (key == "rpy_deg") return fields.numbers(key, d->rpy_deg, 3, 3);
  if (key == "q_wxyz") {
    double q[4] = {};
    if (!fields.numbers(key, q, 4, 4)) return false;
    m.q_T_M = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    return true;
  }
  if (key == "cov") return readCovariance(fields, &m);
  std::string name;  // the dictionary
  if (!fields.text(key, &name)) return false;
  const Dictionary* dict = findDictionary(name);
  if (dict == nullptr) {
    return fields.fail(
        key,
        printed("unknown dictionary '%.40s' (names as OpenCV spells them, e.g. DICT_6X6_250)", name.c_str()));
  }
  m.dictionary = dict->id;
  return true;
}

bool MapReader::readCovariance(Fields& fields, MapMarker* m) {
  const YamlNode& node = *fields.value("cov");
  const std::string path = fields.pathOf("cov");
  const auto isRow = [](const YamlNode& row) { return row.isSequence() && row.items.size() == 6; };
  const bool flat = node.isSequence() && node.items.size() == 36;
  const bool rows =
      node.isSequence() && node.items.size() == 6 && std::all_of(node.items.begin(), node.items.end(), isRow);
  if (!flat && !rows) {
    return fields.failAt(node, path,
                         node.isSequence() ? std::string("must be 36 numbers, or 6 rows of 6, row-major")
                                           : refusal(node, "36 numbers, or 6 rows of 6, row-major"));
  }
  double values[36] = {};
  if (flat && !fields.numbersAt(node, path, values, 36, 36)) return false;
  for (std::size_t r = 0; rows && r < 6; ++r) {
    if (!fields.numbersAt(node.items[r], indexPath(path, r), values + 6 * r, 6, 6)) return false;
  }
  for (int i = 0; i < 36; ++i) m->cov_T_M(i / 6, i % 6) = values[i];
  m->has_covariance = true;
  return true;
}

bool MapReader::finishMarker(Fields& fields, Draft* d) {
  MapMarker& m = d->marker;
  const auto missing = [&](const char* key, const char* hint) {
    return fields.fail(key, std::string("missing required field") + hint);
  };
  if (fields.has("dots")) {
    if (fields.has("id"))
      return fields.fail("id", "not allowed for a dot marker (its id is its dot count, 'dots')");
    if (fields.has("dictionary")) return fields.fail("dictionary", "not allowed for a dot marker");
    m.kind = MarkerKind::kDots;
    m.id = clampToInt(d->dots);
  } else {
    if (!fields.has("dictionary")) return missing("dictionary", " (or 'dots' for a dot marker)");
    if (!fields.has("id")) return missing("id", "");
    m.kind = MarkerKind::kDictionary;
    m.id = clampToInt(d->id);
  }
  if (!fields.has("side_m")) return missing("side_m", "");
  if (!fields.has("t_m")) return missing("t_m", "");
  if (fields.has("q_wxyz") && fields.has("rpy_deg"))
    return fields.fail("rpy_deg", "give either q_wxyz or rpy_deg, not both");
  if (!fields.has("q_wxyz") && !fields.has("rpy_deg")) return missing("q_wxyz", " (or rpy_deg)");
  if (fields.has("rpy_deg")) {
    // Z-Y-X (yaw, pitch, roll) angles: R_T_M = Rz(yaw) * Ry(pitch) * Rx(roll).
    m.q_T_M = Eigen::AngleAxisd(d->rpy_deg[2] * kDegToRad, Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(d->rpy_deg[1] * kDegToRad, Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(d->rpy_deg[0] * kDegToRad, Eigen::Vector3d::UnitX());
  }

  const MarkerFault fault = checkMarker(m);
  if (!fault.ok()) {
    const std::string_view field = fault.field;
    if (field == "id") {
      const Dictionary& dict = dictionary(m.dictionary);
      return fields.fail("id", printed("%lld is outside %s's ids 0..%d", static_cast<long long>(d->id),
                                       dict.name, dict.marker_count - 1));
    }
    if (field == "dots")
      return fields.fail("dots", printed("%lld: %s", static_cast<long long>(d->dots), fault.reason));
    if (field == "side_m") {
      return fields.fail("side_m",
                         std::string(fault.reason) + ", not " + shownValue(*fields.value("side_m")));
    }
    const std::string_view at = field == "q_wxyz" && !fields.has("q_wxyz") ? "rpy_deg" : field;
    return fields.fail(at, fault.reason);
  }
  const int previous = map_->find(m.kind, m.dictionary, m.id);
  if (previous >= 0) {
    if (m.kind == MarkerKind::kDots) {
      return fields.fail(
          "dots", printed("duplicate: a dot marker with %d dots is already markers[%d]", m.id, previous));
    }
    return fields.fail("id", printed("duplicate: %s id %d is already markers[%d]",
                                     dictionary(m.dictionary).name, m.id, previous));
  }
  if (map_->size() >= map_->capacity()) {
    return fields.failAt(*fields.node(), fields.path(),
                         printed("more markers than the map's capacity of %zu", map_->capacity()),
                         StatusCode::kCapacityExceeded);
  }
  const Status added = map_->add(m);
  return added.ok() || fields.fail("", added.detail);
}

}  // namespace

ParseError parseMarkerMap(std::string_view text, MarkerMap* map, MarkerMap* scratch) {
  if (map == nullptr || scratch == nullptr || map == scratch || scratch->capacity() == 0) {
    return ParseError::failure(StatusCode::kInvalidArgument, 0, 0, {},
                               "parseMarkerMap needs a map and a distinct initialised scratch map");
  }
  YamlLimits limits;
  limits.max_bytes = kMaxTextBytes;
  limits.max_nodes = kValuesOutsideMarkers + kValuesPerMarker * scratch->capacity();
  YamlNode root;
  ParseError error = parseYaml(text, &root, limits);
  if (!error.ok()) return error;
  scratch->clear();
  MapReader(scratch, &error).read(root);
  if (error.ok()) map->swap(*scratch);
  return error;
}

ParseError parseMarkerMap(std::string_view text, MarkerMap* map) {
  MarkerMap scratch;
  const std::size_t capacity =
      map != nullptr && map->capacity() > 0 ? map->capacity() : MarkerMap::kDefaultCapacity;
  if (!scratch.init(capacity).ok()) {
    return ParseError::failure(StatusCode::kInvalidArgument, 0, 0, {}, "cannot size a scratch map");
  }
  return parseMarkerMap(text, map, &scratch);
}

}  // namespace fidpose
