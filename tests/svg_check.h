// Checks of the SVG figures (lib/svg_plot.h) without an XML library: check_xml tests
// well-formedness (no DTD, no namespaces): one root element, tags balanced and properly
// nested, quoted attribute values, entities written &name; or &#N;, and nothing but comments,
// processing instructions and white space outside the root; gnuplot_series counts the lines.
#pragma once

#include <cctype>
#include <string>
#include <vector>

namespace lyapkit::test {

struct XmlCheck {
  std::string error;  // empty when well formed
  std::string root;   // the root element's name
  size_t elements = 0;
};

inline XmlCheck check_xml(const std::string& text) {
  XmlCheck r;
  std::vector<std::string> open;
  auto fail = [&](const std::string& what, size_t at) {
    r.error = what + " at offset " + std::to_string(at);
    return r;
  };
  auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
           c == '.' || (c & 0x80);
  };
  auto entity_ok = [&](size_t at) {  // text[at] == '&'
    const size_t end = text.find(';', at);
    if (end == std::string::npos || end == at + 1) return false;
    for (size_t k = at + 1; k < end; ++k)
      if (!std::isalnum(static_cast<unsigned char>(text[k])) && !(k == at + 1 && text[k] == '#'))
        return false;
    return true;
  };
  size_t i = 0;
  bool closed_root = false;
  while (i < text.size()) {
    if (text[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(text[i])))
        return fail("text outside the root element", i);
      if (text[i] == '&' && !entity_ok(i)) return fail("bad entity", i);
      ++i;
      continue;
    }
    size_t skip_to = std::string::npos;  // past a comment, CDATA or processing instruction
    for (const auto& [start, stop] : {std::pair<std::string, std::string>{"<!--", "-->"},
                                      {"<![CDATA[", "]]>"},
                                      {"<?", "?>"},
                                      {"<!DOCTYPE", ">"}}) {
      if (text.compare(i, start.size(), start) != 0) continue;
      const size_t end = text.find(stop, i);
      if (end == std::string::npos) return fail("unterminated " + start, i);
      skip_to = end + stop.size();
      break;
    }
    if (skip_to != std::string::npos) {
      i = skip_to;
      continue;
    }
    {
      const bool closing = text.compare(i, 2, "</") == 0;
      size_t k = i + (closing ? 2 : 1);
      const size_t name_start = k;
      while (k < text.size() && name_char(text[k])) ++k;
      const std::string name = text.substr(name_start, k - name_start);
      if (name.empty()) return fail("a tag without a name", i);
      bool empty = false;
      while (true) {  // attributes up to > or />
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size()) return fail("unterminated tag <" + name, i);
        if (text[k] == '>') break;
        if (!closing && text.compare(k, 2, "/>") == 0) {
          empty = true;
          ++k;
          break;
        }
        if (closing) return fail("attributes in a closing tag", k);
        const size_t attr = k;
        while (k < text.size() && name_char(text[k])) ++k;
        if (k == attr) return fail("bad attribute in <" + name, k);
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size() || text[k] != '=') return fail("attribute without a value", k);
        ++k;
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        if (k >= text.size() || (text[k] != '"' && text[k] != '\''))
          return fail("unquoted value", k);
        const size_t end = text.find(text[k], k + 1);
        if (end == std::string::npos) return fail("unterminated attribute value", k);
        for (size_t v = k + 1; v < end; ++v) {
          if (text[v] == '<') return fail("< in an attribute value", v);
          if (text[v] == '&' && !entity_ok(v)) return fail("bad entity", v);
        }
        k = end + 1;
      }
      if (closing) {
        if (open.empty() || open.back() != name) return fail("mismatched </" + name + ">", i);
        open.pop_back();
        if (open.empty()) closed_root = true;
      } else {
        if (open.empty()) {
          if (closed_root || !r.root.empty()) return fail("a second root element", i);
          r.root = name;
        }
        ++r.elements;
        if (!empty) open.push_back(name);
        if (empty && open.empty()) closed_root = true;
      }
      i = k + 1;
    }
  }
  if (!open.empty()) r.error = "unclosed <" + open.back() + ">";
  if (r.root.empty()) r.error = "no root element";
  return r;
}

// The number of plotted series: gnuplot's svg terminal wraps each in <g id="gnuplot_plot_...">.
inline size_t gnuplot_series(const std::string& svg) {
  const std::string tag = "<g id=\"gnuplot_plot_";
  size_t n = 0;
  for (size_t at = svg.find(tag); at != std::string::npos; at = svg.find(tag, at + 1)) ++n;
  return n;
}

}  // namespace lyapkit::test
