// A small strict JSON reader and writer (RFC 8259), enough for transfer functions, ParaView
// presets and session files. Numbers are doubles; objects keep key order. Errors (malformed
// text, a duplicate key, a number that overflows a double, text after the document, nesting
// deeper than 512) name the line and column.
//
// Why ours and not nlohmann-json (nlohmann-json3-dev, checked with 3.11.2): nlohmann accepts a
// duplicate key silently (the last value wins), and the parser callback that could refuse it is
// told neither line nor column; its number-overflow error ("1e999") has no position either. So
// keeping these errors with their positions would take a callback, a second scan for positions
// and a conversion into the tree type the TF, session, preset and bench code use, which is about
// as much code as this parser (300 lines with the writer), and it is fuzzed already
// (scripts/fuzz.sh, tests/fuzz). The standard says objects "SHOULD" have unique keys; we refuse
// them because a TF or session that says two things says neither.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tauview {

class Json {
 public:
  enum class Type { null, boolean, number, string, array, object };

  Json() = default;
  static Json number(double v);
  static Json boolean(bool v);
  static Json string(std::string v);
  static Json array();
  static Json object();

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::null; }
  bool is_number() const { return type_ == Type::number; }
  bool is_string() const { return type_ == Type::string; }
  bool is_array() const { return type_ == Type::array; }
  bool is_object() const { return type_ == Type::object; }
  bool is_bool() const { return type_ == Type::boolean; }

  double as_number() const { return number_; }
  bool as_bool() const { return bool_; }
  const std::string& as_string() const { return string_; }
  const std::vector<Json>& items() const { return items_; }
  const std::vector<std::pair<std::string, Json>>& members() const { return members_; }

  // Object lookup; nullptr when absent (or not an object).
  const Json* find(const std::string& key) const;
  // Builders.
  Json& push(Json v);
  Json& set(const std::string& key, Json v);      // replaces an existing key
  Json& append(std::string key, Json v);             // the caller knows the key is new

  // Throws Error("<what>: JSON syntax error at line L column C: ...") on malformed text.
  static Json parse(const std::string& text, const std::string& what);
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  Type type_ = Type::null;
  double number_ = 0;
  bool bool_ = false;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace tauview
