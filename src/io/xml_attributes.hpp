// Strict attribute reading for the XML readers: every failure names the file,
// the element, the attribute and the offending value.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <pugixml.hpp>

namespace auvplan::io {

class XmlElementReader {
 public:
  XmlElementReader(const pugi::xml_node& node, const std::string& source) : node_(node), source_(source) {}

  [[nodiscard]] double required_number(const char* attribute) const;
  [[nodiscard]] std::optional<double> optional_number(const char* attribute) const;
  [[nodiscard]] double number_or(const char* attribute, double fallback) const {
    return optional_number(attribute).value_or(fallback);
  }
  [[nodiscard]] int integer_or(const char* attribute, int fallback) const;
  [[nodiscard]] std::string required_text(const char* attribute) const;
  [[nodiscard]] std::optional<std::string> optional_text(const char* attribute) const;
  /// Rejects attributes not in `known` (catches typos such as "sped").
  void reject_unknown_attributes(const std::vector<std::string>& known) const;
  /// Rejects child elements and text in an element that takes only attributes,
  /// so nothing in a file is ever silently ignored.
  void reject_content() const;

  /// "FILE: <element attribute="value">"
  [[nodiscard]] std::string where(const char* attribute) const;
  [[nodiscard]] std::string where() const;
  [[noreturn]] void fail(const char* attribute, const std::string& problem) const;

 private:
  pugi::xml_node node_;
  const std::string& source_;
};

/// Rejects names, attribute values and text that are not UTF-8, naming the
/// element and attribute (the value shown with \xHH escapes). Throws InputError.
void check_utf8_document(const pugi::xml_document& doc, const std::string& source);

/// Parses a finite decimal number; nullopt when the whole text is not one.
[[nodiscard]] std::optional<double> parse_finite_number(const std::string& text);

}  // namespace auvplan::io
