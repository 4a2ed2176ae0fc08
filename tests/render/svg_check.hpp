// Test helpers: SVG documents parsed back (a small, strict XML 1.0 reader: elements, attributes
// in double quotes, character data with the five predefined entities, one <?xml?> declaration),
// independent of the writer in src/render/drawing.cpp.
#pragma once

#include <cctype>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "dqm/render/color.hpp"

namespace dqm::render::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  ///< character data directly inside (entities decoded)
};

/// Parses `doc`; false (with the reason) unless it is well formed with one root element.
/// Every element is appended to `out` in document order.
inline bool parseXml(const std::string& doc, std::vector<XmlElement>& out,
                     std::string* why = nullptr) {
  auto fail = [&](const std::string& w, std::size_t at) {
    if (why) *why = w + " at byte " + std::to_string(at);
    return false;
  };
  auto isName = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' ||
           c == '.';
  };
  auto decode = [&](const std::string& s, std::string& to, std::size_t at) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '<') return fail("'<' in character data", at);
      if (s[i] != '&') {
        to += s[i];
        continue;
      }
      const auto semi = s.find(';', i);
      if (semi == std::string::npos) return fail("unterminated entity", at);
      const std::string e = s.substr(i + 1, semi - i - 1);
      static const std::map<std::string, char> ents = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto it = ents.find(e);
      if (it == ents.end()) return fail("unknown entity &" + e + ";", at);
      to += it->second;
      i = semi;
    }
    return true;
  };
  std::size_t i = 0;
  if (doc.rfind("<?xml", 0) == 0) {
    i = doc.find("?>");
    if (i == std::string::npos) return fail("unterminated declaration", 0);
    i += 2;
  }
  std::vector<std::size_t> open;  // indices into out
  int roots = 0;
  while (i < doc.size()) {
    const auto lt = doc.find('<', i);
    const std::string chars = doc.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    if (open.empty()) {
      for (char c : chars)
        if (!std::isspace(static_cast<unsigned char>(c)))
          return fail("text outside the root element", i);
    } else if (!decode(chars, out[open.back()].text, i)) {
      return false;
    }
    if (lt == std::string::npos) break;
    i = lt + 1;
    if (i < doc.size() && doc[i] == '/') {  // end tag
      std::size_t j = i + 1;
      while (j < doc.size() && isName(doc[j])) ++j;
      const std::string name = doc.substr(i + 1, j - i - 1);
      if (j >= doc.size() || doc[j] != '>') return fail("bad end tag", i);
      if (open.empty() || out[open.back()].name != name)
        return fail("mismatched </" + name + ">", i);
      open.pop_back();
      i = j + 1;
      continue;
    }
    std::size_t j = i;
    while (j < doc.size() && isName(doc[j])) ++j;
    if (j == i) return fail("bad tag name", i);
    XmlElement e;
    e.name = doc.substr(i, j - i);
    bool selfClosing = false;
    for (;;) {
      while (j < doc.size() && std::isspace(static_cast<unsigned char>(doc[j]))) ++j;
      if (j >= doc.size()) return fail("unterminated tag", i);
      if (doc[j] == '>') {
        ++j;
        break;
      }
      if (doc[j] == '/' && j + 1 < doc.size() && doc[j + 1] == '>') {
        selfClosing = true;
        j += 2;
        break;
      }
      std::size_t k = j;
      while (k < doc.size() && isName(doc[k])) ++k;
      if (k == j || k + 1 >= doc.size() || doc[k] != '=' || doc[k + 1] != '"')
        return fail("bad attribute", j);
      const std::string an = doc.substr(j, k - j);
      const auto q = doc.find('"', k + 2);
      if (q == std::string::npos) return fail("unterminated attribute", j);
      std::string value;
      if (!decode(doc.substr(k + 2, q - k - 2), value, k)) return false;
      if (e.attrs.count(an)) return fail("duplicate attribute " + an, j);
      e.attrs[an] = value;
      j = q + 1;
    }
    if (open.empty()) ++roots;
    if (roots > 1) return fail("second root element", i);
    out.push_back(std::move(e));
    if (!selfClosing) open.push_back(out.size() - 1);
    i = j;
  }
  if (!open.empty()) return fail("unclosed <" + out[open.back()].name + ">", doc.size());
  if (roots != 1) return fail("no root element", 0);
  return true;
}

/// The elements of `name` among `all`.
inline std::vector<XmlElement> elementsNamed(const std::vector<XmlElement>& all,
                                             const std::string& name) {
  std::vector<XmlElement> out;
  for (const auto& e : all)
    if (e.name == name) out.push_back(e);
  return out;
}

/// "#rrggbb" of a color.
inline std::string hexColor(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

}  // namespace dqm::render::testing
