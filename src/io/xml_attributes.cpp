#include "io/xml_attributes.hpp"

#include <charconv>
#include <cmath>

#include "auvplan/error.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan::io {

std::optional<double> parse_finite_number(const std::string& text) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  while (begin < end && (*begin == ' ' || *begin == '\t')) ++begin;
  while (end > begin && (end[-1] == ' ' || end[-1] == '\t')) --end;
  if (begin < end && *begin == '+') ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || begin == end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string XmlElementReader::where() const { return source_ + ": <" + node_.name() + ">"; }

std::string XmlElementReader::where(const char* attribute) const {
  const pugi::xml_attribute a = node_.attribute(attribute);
  std::string text = source_ + ": <" + node_.name() + " " + attribute;
  if (a) text += std::string("=\"") + a.value() + "\"";
  return text + ">";
}

void XmlElementReader::fail(const char* attribute, const std::string& problem) const {
  throw InputError(where(attribute) + ": " + problem);
}

std::optional<std::string> XmlElementReader::optional_text(const char* attribute) const {
  const pugi::xml_attribute a = node_.attribute(attribute);
  if (!a) return std::nullopt;
  return std::string(a.value());
}

std::string XmlElementReader::required_text(const char* attribute) const {
  auto text = optional_text(attribute);
  if (!text) fail(attribute, "missing required attribute '" + std::string(attribute) + "'");
  return *text;
}

std::optional<double> XmlElementReader::optional_number(const char* attribute) const {
  const auto text = optional_text(attribute);
  if (!text) return std::nullopt;
  const auto value = parse_finite_number(*text);
  if (!value) fail(attribute, "'" + *text + "' is not a finite number");
  return value;
}

double XmlElementReader::required_number(const char* attribute) const {
  if (!node_.attribute(attribute)) fail(attribute, "missing required attribute '" + std::string(attribute) + "'");
  return *optional_number(attribute);
}

int XmlElementReader::integer_or(const char* attribute, int fallback) const {
  const auto value = optional_number(attribute);
  if (!value) return fallback;
  if (*value != std::floor(*value) || std::abs(*value) > 1e9) fail(attribute, "must be a whole number");
  return static_cast<int>(*value);
}

void XmlElementReader::reject_unknown_attributes(const std::vector<std::string>& known) const {
  for (const pugi::xml_attribute& a : node_.attributes()) {
    bool found = false;
    for (const auto& k : known) found = found || k == a.name();
    if (!found) {
      std::string list;
      for (const auto& k : known) list += " " + k;
      fail(a.name(), "unknown attribute (known:" + list + ")");
    }
  }
}

void XmlElementReader::reject_content() const {
  for (const pugi::xml_node& child : node_.children()) {
    if (child.type() == pugi::node_element) {
      throw InputError(where() + ": unexpected element <" + std::string(child.name()) + "> inside (<" +
                       node_.name() + "> takes attributes only)");
    }
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      std::string text = child.value();
      if (text.find_first_not_of(" \t\r\n") == std::string::npos) continue;
      if (text.size() > 40) text = text.substr(0, 40) + "...";
      throw InputError(where() + ": unexpected text \"" + escape_invalid_utf8(text) + "\" inside (<" + node_.name() +
                       "> takes attributes only)");
    }
  }
}

void check_utf8_document(const pugi::xml_document& doc, const std::string& source) {
  // Iterative walk: a deeply nested document must not exhaust the stack.
  pugi::xml_node node = doc.first_child();
  while (node) {
    const std::string element = escape_invalid_utf8(node.name());
    if (!is_valid_utf8(node.name())) throw InputError(source + ": <" + element + ">: the element name is not UTF-8");
    for (const pugi::xml_attribute& a : node.attributes()) {
      if (!is_valid_utf8(a.name()) || !is_valid_utf8(a.value())) {
        throw InputError(source + ": <" + element + " " + escape_invalid_utf8(a.name()) + "=\"" +
                         escape_invalid_utf8(a.value()) + "\">: not UTF-8 (names and text must be UTF-8)");
      }
    }
    if (!is_valid_utf8(node.value())) {
      const std::string parent = escape_invalid_utf8(node.parent().name());
      throw InputError(source + ": <" + parent + ">: text \"" + escape_invalid_utf8(node.value()) + "\" is not UTF-8");
    }
    if (node.first_child()) {
      node = node.first_child();
      continue;
    }
    while (node && !node.next_sibling()) node = node.parent();
    if (node) node = node.next_sibling();
  }
}

}  // namespace auvplan::io
