// SPDX-License-Identifier: Apache-2.0
#include "text/yaml.hpp"

#include <yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <unordered_set>
#include <utility>

#include "text/fields.hpp"
#include "text/utf8.hpp"

namespace fidpose {

namespace {

constexpr std::string_view kCoreTagPrefix = "tag:yaml.org,2002:";
constexpr std::string_view kOpenCvHeader = "%YAML:1.0";
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

/// The 1-based line and column of byte `offset` of `text` (the text after a leading byte order mark, so
/// that they agree with libyaml's marks): lines end at LF, CRLF or a lone CR; columns count characters.
void positionOf(std::string_view text, std::size_t offset, int* line, int* column) {
  offset = std::min(offset, text.size());
  *line = 1;
  *column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    const char c = text[i];
    if (c == '\n' || (c == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) {
      ++*line;
      *column = 1;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80 && c != '\r') {
      ++*column;  // a character starts here (not a UTF-8 continuation byte, not the CR of a CRLF)
    }
  }
}

/// True when libyaml's reader takes every byte of `text`: well-formed UTF-8 without control characters
/// other than tab, line feed and carriage return (no DEL, no C1 control but NEL).
bool readableByLibyaml(std::string_view text) {
  if (!validUtf8(text)) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) return false;
    if (c == 0xC2 && i + 1 < text.size()) {
      const auto next = static_cast<unsigned char>(text[i + 1]);
      if (next >= 0x80 && next <= 0x9F && next != 0x85) return false;
    }
  }
  return true;
}

/// What the text may not hold (`text` is after a leading byte order mark): a NUL byte (libyaml's scanner
/// takes it for the end of the text), a byte order mark anywhere else (an invisible character that makes
/// two equal-looking keys differ), a UTF-16 byte order mark at the start. With `first_only`, a NUL or a
/// mark is reported only when no byte before it is one libyaml refuses (then libyaml names that earlier
/// byte), so that the error is always at the first bad byte.
ParseError checkBytes(std::string_view text, bool first_only) {
  if (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF") {
    return ParseError::failure(StatusCode::kParseError, 1, 1, {},
                               "a UTF-16 byte order mark: the text must be UTF-8");
  }
  const std::size_t at = std::min(text.find('\0'), text.find(kUtf8Bom));
  if (at == std::string_view::npos || (first_only && !readableByLibyaml(text.substr(0, at)))) {
    return ParseError::success();
  }
  int line = 0;
  int column = 0;
  positionOf(text, at, &line, &column);
  if (text[at] == '\0') return ParseError::failure(StatusCode::kParseError, line, column, {}, "a NUL byte");
  return ParseError::failure(StatusCode::kParseError, line, column, {},
                             "a byte order mark (U+FEFF) is allowed only as the text's first character");
}

/// One collection being built: its node, and for a mapping the key waiting for its value.
struct Frame {
  YamlNode node;
  bool have_key = false;
  YamlEntry pending;
  std::unordered_set<std::string> keys;
};

/// libyaml's parser and event, released on every path out.
class EventSource {
 public:
  explicit EventSource(std::string_view text) : text_(text) {
    ready_ = yaml_parser_initialize(&parser_) != 0;
    if (ready_) {
      yaml_parser_set_input_string(&parser_, reinterpret_cast<const unsigned char*>(text.data()),
                                   text.size());
      // UTF-8 only: libyaml would otherwise take a UTF-16 byte order mark as a reason to decode UTF-16.
      yaml_parser_set_encoding(&parser_, YAML_UTF8_ENCODING);
    }
  }
  ~EventSource() {
    if (have_event_) yaml_event_delete(&event_);
    if (ready_) yaml_parser_delete(&parser_);
  }
  EventSource(const EventSource&) = delete;
  EventSource& operator=(const EventSource&) = delete;

  [[nodiscard]] bool ready() const { return ready_; }
  /// The next event, or false with the parser's error.
  bool next() {
    if (have_event_) yaml_event_delete(&event_);
    have_event_ = yaml_parser_parse(&parser_, &event_) != 0;
    return have_event_;
  }
  [[nodiscard]] const yaml_event_t& event() const { return event_; }

  /// libyaml's own account of why it stopped: its problem, where, and the construct it was in.
  [[nodiscard]] ParseError error() const {
    if (parser_.error == YAML_READER_ERROR) return readerError();
    const yaml_mark_t& at = parser_.problem_mark;
    const char* problem = parser_.problem != nullptr ? parser_.problem : "malformed YAML";
    if (parser_.context != nullptr && parser_.context_mark.line != at.line) {
      return ParseError::failure(StatusCode::kParseError, static_cast<int>(at.line) + 1,
                                 static_cast<int>(at.column) + 1, {}, "%s %s that starts at line %d", problem,
                                 parser_.context, static_cast<int>(parser_.context_mark.line) + 1);
    }
    if (parser_.context != nullptr) {
      return ParseError::failure(StatusCode::kParseError, static_cast<int>(at.line) + 1,
                                 static_cast<int>(at.column) + 1, {}, "%s %s", problem, parser_.context);
    }
    return ParseError::failure(StatusCode::kParseError, static_cast<int>(at.line) + 1,
                               static_cast<int>(at.column) + 1, {}, "%s", problem);
  }

 private:
  /// A bad byte (invalid UTF-8, a control character): libyaml gives its offset only, not a mark.
  [[nodiscard]] ParseError readerError() const {
    int line = 1;
    int column = 1;
    positionOf(text_, parser_.problem_offset, &line, &column);
    const char* problem = parser_.problem != nullptr ? parser_.problem : "unreadable text";
    return ParseError::failure(StatusCode::kParseError, line, column, {}, "%s", problem);
  }

  std::string_view text_;
  yaml_parser_t parser_{};
  yaml_event_t event_{};
  bool ready_ = false;
  bool have_event_ = false;
};

ParseError errorAt(const yaml_mark_t& at, const char* what) {
  return ParseError::failure(StatusCode::kParseError, static_cast<int>(at.line) + 1,
                             static_cast<int>(at.column) + 1, {}, "%s", what);
}

/// Builds the tree from libyaml's events.
class TreeBuilder {
 public:
  explicit TreeBuilder(const YamlLimits& limits) : limits_(limits) {}

  ParseError run(EventSource& events) {
    while (true) {
      if (!events.next()) return events.error();
      const yaml_event_t& e = events.event();
      if (e.type == YAML_STREAM_END_EVENT) return ParseError::success();
      if (ParseError error = take(e); !error.ok()) return error;
    }
  }

  YamlNode& root() { return root_; }

 private:
  ParseError take(const yaml_event_t& e) {
    switch (e.type) {
      case YAML_DOCUMENT_START_EVENT:
        if (documents_++ > 0) return errorAt(e.start_mark, "a second document (only one is read)");
        return ParseError::success();
      case YAML_ALIAS_EVENT: return errorAt(e.start_mark, "aliases (*name) are not accepted");
      case YAML_SCALAR_EVENT: return scalar(e);
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: return open(e);
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: return close();
      default: return ParseError::success();
    }
  }

  ParseError countNode(const yaml_event_t& e) {
    if (++nodes_ > limits_.max_nodes) {
      return ParseError::failure(StatusCode::kCapacityExceeded, static_cast<int>(e.start_mark.line) + 1,
                                 static_cast<int>(e.start_mark.column) + 1, {},
                                 "more than %zu values (the reader's limit)", limits_.max_nodes);
    }
    return ParseError::success();
  }

  /// The key path of `key` in the mapping being built ("markers[2].id").
  [[nodiscard]] std::string pathTo(std::string_view key) const {
    std::string path;
    for (std::size_t i = 0; i + 1 < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      path = f.node.isSequence() ? indexPath(path, f.node.items.size()) : joinPath(path, f.pending.key);
    }
    return joinPath(path, key);
  }

  [[nodiscard]] bool expectingKey() const {
    return !stack_.empty() && stack_.back().node.isMapping() && !stack_.back().have_key;
  }

  ParseError scalar(const yaml_event_t& e) {
    const auto& s = e.data.scalar;
    if (s.anchor != nullptr) return errorAt(e.start_mark, "anchors (&name) are not accepted");
    if (s.tag != nullptr) return errorAt(e.start_mark, "tags on scalars are not accepted");
    if (ParseError error = countNode(e); !error.ok()) return error;
    const std::string_view text(reinterpret_cast<const char*>(s.value), s.length);
    const bool quoted = s.style != YAML_PLAIN_SCALAR_STYLE;
    const int line = static_cast<int>(e.start_mark.line) + 1;
    const int column = static_cast<int>(e.start_mark.column) + 1;
    if (expectingKey()) {
      Frame& f = stack_.back();
      if (!f.keys.emplace(text).second) {
        return ParseError::failure(StatusCode::kParseError, line, column, pathTo(text),
                                   "duplicate key '%.*s'",
                                   static_cast<int>(std::min<std::size_t>(text.size(), 64)), text.data());
      }
      f.pending = YamlEntry{};
      f.pending.key.assign(text);
      f.pending.key_quoted = quoted;
      f.pending.line = line;
      f.pending.column = column;
      f.have_key = true;
      return ParseError::success();
    }
    YamlNode node;
    node.line = line;
    node.column = column;
    if (!quoted && text.empty()) {
      node.kind = YamlNode::Kind::kNull;
    } else {
      node.kind = YamlNode::Kind::kScalar;
      node.text.assign(text);
      node.quoted = quoted;
    }
    attach(std::move(node));
    return ParseError::success();
  }

  ParseError open(const yaml_event_t& e) {
    const bool mapping = e.type == YAML_MAPPING_START_EVENT;
    const yaml_char_t* anchor = mapping ? e.data.mapping_start.anchor : e.data.sequence_start.anchor;
    const yaml_char_t* tag = mapping ? e.data.mapping_start.tag : e.data.sequence_start.tag;
    if (anchor != nullptr) return errorAt(e.start_mark, "anchors (&name) are not accepted");
    if (expectingKey()) return errorAt(e.start_mark, "a key must be a scalar");
    if (!mapping && tag != nullptr) return errorAt(e.start_mark, "tags on sequences are not accepted");
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      return ParseError::failure(StatusCode::kCapacityExceeded, static_cast<int>(e.start_mark.line) + 1,
                                 static_cast<int>(e.start_mark.column) + 1, {},
                                 "nested deeper than %d collections (the reader's limit)", limits_.max_depth);
    }
    if (ParseError error = countNode(e); !error.ok()) return error;
    Frame f;
    f.node.kind = mapping ? YamlNode::Kind::kMapping : YamlNode::Kind::kSequence;
    f.node.flow = mapping ? e.data.mapping_start.style == YAML_FLOW_MAPPING_STYLE
                          : e.data.sequence_start.style == YAML_FLOW_SEQUENCE_STYLE;
    f.node.line = static_cast<int>(e.start_mark.line) + 1;
    f.node.column = static_cast<int>(e.start_mark.column) + 1;
    if (tag != nullptr) {
      std::string_view t(reinterpret_cast<const char*>(tag));
      if (t.substr(0, kCoreTagPrefix.size()) == kCoreTagPrefix) t.remove_prefix(kCoreTagPrefix.size());
      f.node.tag.assign(t);
    }
    stack_.push_back(std::move(f));
    return ParseError::success();
  }

  ParseError close() {
    YamlNode node = std::move(stack_.back().node);
    stack_.pop_back();
    attach(std::move(node));
    return ParseError::success();
  }

  void attach(YamlNode&& node) {
    if (stack_.empty()) {
      root_ = std::move(node);
      return;
    }
    Frame& f = stack_.back();
    if (f.node.isSequence()) {
      f.node.items.push_back(std::move(node));
      return;
    }
    // A block collection under a key starts on the lines below it; errors about it point at its key.
    if (!node.flow && (node.isMapping() || node.isSequence())) {
      node.line = f.pending.line;
      node.column = f.pending.column;
    }
    f.pending.value = std::move(node);
    f.node.entries.push_back(std::move(f.pending));
    f.have_key = false;
  }

  const YamlLimits& limits_;
  std::vector<Frame> stack_;
  YamlNode root_;
  std::size_t nodes_ = 0;
  int documents_ = 0;
};

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// Digits from `i`; returns how many. `*leading_zero` tells whether a multi-digit run starts with 0.
std::size_t digitRun(std::string_view s, std::size_t i, bool* leading_zero) {
  std::size_t n = 0;
  while (i + n < s.size() && isDigit(s[i + n])) ++n;
  if (leading_zero != nullptr) *leading_zero = n > 1 && s[i] == '0';
  return n;
}

}  // namespace

const YamlEntry* YamlNode::findEntry(std::string_view key) const {
  if (kind != Kind::kMapping) return nullptr;
  for (const YamlEntry& e : entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const YamlNode* YamlNode::find(std::string_view key) const {
  const YamlEntry* e = findEntry(key);
  return e != nullptr ? &e->value : nullptr;
}

const char* yamlKindName(YamlNode::Kind kind) {
  switch (kind) {
    case YamlNode::Kind::kNull: return "null";
    case YamlNode::Kind::kScalar: return "scalar";
    case YamlNode::Kind::kSequence: return "sequence";
    case YamlNode::Kind::kMapping: return "mapping";
  }
  return "?";
}

ParseError parseYaml(std::string_view text, YamlNode* root, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    return ParseError::failure(StatusCode::kCapacityExceeded, 0, 0, {},
                               "%zu bytes: larger than the reader's limit of %zu bytes", text.size(),
                               limits.max_bytes);
  }
  // A leading byte order mark is not part of the text: lines and columns count from after it.
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  if (ParseError error = checkBytes(text, true); !error.ok()) return error;
  // OpenCV's `%YAML:1.0` is not a YAML directive: read it as the comment it stands for (same length, so
  // every line and column stays where it was).
  std::string patched;
  if (text.substr(0, kOpenCvHeader.size()) == kOpenCvHeader) {
    patched.assign(text);
    patched[0] = '#';
    text = patched;
  }
  EventSource events(text);
  if (!events.ready()) return ParseError::failure(StatusCode::kCapacityExceeded, 0, 0, {}, "out of memory");
  TreeBuilder builder(limits);
  ParseError error = builder.run(events);
  if (error.ok()) error = checkBytes(text, false);  // refused even where libyaml took them
  if (error.ok() && root != nullptr) *root = std::move(builder.root());
  return error;
}

bool parseDecimal(std::string_view s, double* value) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  bool leading_zero = false;
  const std::size_t whole = digitRun(s, i, &leading_zero);
  if (leading_zero) return false;
  i += whole;
  std::size_t fraction = 0;
  if (i < s.size() && s[i] == '.') {
    fraction = digitRun(s, i + 1, nullptr);
    i += 1 + fraction;
  }
  if (whole + fraction == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exponent = digitRun(s, i, nullptr);
    if (exponent == 0) return false;
    i += exponent;
  }
  if (i != s.size()) return false;
  // from_chars takes no '+'; the grammar above is checked, so what it reads is the whole text.
  const std::size_t start = s[0] == '+' ? 1 : 0;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data() + start, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool parseInteger(std::string_view s, std::int64_t* value) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  bool leading_zero = false;
  const std::size_t n = digitRun(s, i, &leading_zero);
  if (n == 0 || leading_zero || i + n != s.size()) return false;
  const std::size_t start = s[0] == '+' ? 1 : 0;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data() + start, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return false;
  *value = v;
  return true;
}

bool scalarToDouble(const YamlNode& node, double* value) {
  return node.isScalar() && !node.quoted && parseDecimal(node.text, value);
}

bool scalarToInt(const YamlNode& node, std::int64_t* value) {
  return node.isScalar() && !node.quoted && parseInteger(node.text, value);
}

bool scalarToBool(const YamlNode& node, bool* value) {
  if (!node.isScalar() || node.quoted) return false;
  if (node.text == "true") {
    *value = true;
  } else if (node.text == "false") {
    *value = false;
  } else {
    return false;
  }
  return true;
}

}  // namespace fidpose
