// SPDX-License-Identifier: Apache-2.0
#pragma once

// Test helpers for the host tools' text outputs (SVG documents, reports).

#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>
#include <vector>

namespace fidpose::tools {

/// Empty when `xml` is well-formed as far as these documents go: every element closed in order, one root
/// element (svg), quoted attributes, entities only of the five predefined kinds; else what was wrong.
inline std::string wellFormedProblem(const std::string& xml) {
  std::vector<std::string> open;
  int roots = 0;
  auto checkEntities = [](const std::string& text) -> bool {
    for (std::size_t i = text.find('&'); i != std::string::npos; i = text.find('&', i + 1)) {
      bool known = false;
      for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
        known |= text.compare(i, std::strlen(e), e) == 0;
      if (!known) return false;
    }
    return true;
  };
  std::size_t i = 0;
  while (i < xml.size()) {
    if (xml[i] != '<') {
      const std::size_t next = std::min(xml.find('<', i), xml.size());
      const std::string text = xml.substr(i, next - i);
      if (open.empty() && text.find_first_not_of(" \n\r\t") != std::string::npos)
        return "text outside the root";
      if (text.find('>') != std::string::npos) return "unescaped > in text";
      if (!checkEntities(text)) return "bad entity in text: " + text;
      i = next;
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      const std::size_t end = xml.find("?>", i);
      if (end == std::string::npos || i != 0) return "bad processing instruction";
      i = end + 2;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i);
      if (end == std::string::npos) return "unclosed comment";
      i = end + 3;
      continue;
    }
    const bool closing = xml.compare(i, 2, "</") == 0;
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < xml.size() &&
           (std::isalnum(static_cast<unsigned char>(xml[j])) || xml[j] == '-' || xml[j] == ':'))
      ++j;
    const std::string name = xml.substr(name_start, j - name_start);
    if (name.empty()) return "tag without a name at " + std::to_string(i);
    // Attributes: name="value" pairs; '>' ends the tag only outside quotes.
    char quote = 0;
    std::string value;
    for (; j < xml.size(); ++j) {
      const char c = xml[j];
      if (quote != 0) {
        if (c == quote) {
          if (!checkEntities(value)) return "bad entity in attribute of <" + name + ">";
          if (value.find('<') != std::string::npos) return "< in an attribute of <" + name + ">";
          quote = 0;
        } else {
          value += c;
        }
      } else if (c == '"' || c == '\'') {
        if (xml[j - 1] != '=') return "attribute value without = in <" + name + ">";
        quote = c;
        value.clear();
      } else if (c == '>' || c == '<') {
        break;
      }
    }
    if (j >= xml.size() || xml[j] != '>') return "unterminated tag <" + name + ">";
    const bool self_closing = xml[j - 1] == '/';
    if (closing) {
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes " + (open.empty() ? "nothing" : open.back());
      open.pop_back();
    } else if (!self_closing) {
      if (open.empty()) ++roots;
      if (open.empty() && name != "svg") return "root element is " + name;
      open.push_back(name);
    } else if (open.empty()) {
      return "self-closed element outside the root";
    }
    i = j + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return {};
}

inline std::size_t countOf(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

}  // namespace fidpose::tools
