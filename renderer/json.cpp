#include "json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_set>

#include "error.h"

namespace tauview {

Json Json::number(double v) { Json j; j.type_ = Type::number; j.number_ = v; return j; }
Json Json::boolean(bool v) { Json j; j.type_ = Type::boolean; j.bool_ = v; return j; }
Json Json::string(std::string v) { Json j; j.type_ = Type::string; j.string_ = std::move(v); return j; }
Json Json::array() { Json j; j.type_ = Type::array; return j; }
Json Json::object() { Json j; j.type_ = Type::object; return j; }

const Json* Json::find(const std::string& key) const {
  if (type_ != Type::object) return nullptr;
  for (auto& [k, v] : members_)
    if (k == key) return &v;
  return nullptr;
}

Json& Json::push(Json v) {
  items_.push_back(std::move(v));
  return items_.back();
}

Json& Json::append(std::string key, Json v) {
  members_.emplace_back(std::move(key), std::move(v));
  return members_.back().second;
}

Json& Json::set(const std::string& key, Json v) {
  for (auto& [k, old] : members_)
    if (k == key) return old = std::move(v);
  members_.emplace_back(key, std::move(v));
  return members_.back().second;
}

// [SECTION] Parser

namespace {

constexpr int kMaxDepth = 256;  // deeper nesting is rejected rather than overflowing the stack

class Parser {
 public:
  Parser(const std::string& text, const std::string& what) : s_(text), what_(what) {}

  Json parse_document() {
    skip_ws();
    Json v = parse_value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the end of the document");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) {
    int line = 1, col = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) {
      if (s_[i] == '\n') ++line, col = 1;
      else ++col;
    }
    throw Error(what_ + ": JSON syntax error at line " + std::to_string(line) + " column " +
                std::to_string(col) + ": " + msg);
  }
  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool eat(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) { ++pos_; return true; }
    return false;
  }
  void expect_word(const char* w) {
    for (const char* p = w; *p; ++p)
      if (!eat(*p)) fail(std::string("invalid literal (expected '") + w + "')");
  }

  Json parse_value(int depth) {
    if (depth > kMaxDepth) fail("nesting too deep");
    if (pos_ >= s_.size()) fail("unexpected end of input");
    char c = s_[pos_];
    if (c == '{') return parse_object(depth);
    if (c == '[') return parse_array(depth);
    if (c == '"') return Json::string(parse_string());
    if (c == 't') { expect_word("true"); return Json::boolean(true); }
    if (c == 'f') { expect_word("false"); return Json::boolean(false); }
    if (c == 'n') { expect_word("null"); return Json(); }
    if (c == '-' || (c >= '0' && c <= '9')) return parse_number();
    fail(std::string("unexpected character '") + c + "'");
  }

  Json parse_object(int depth) {
    Json obj = Json::object();
    std::unordered_set<std::string> seen;
    ++pos_;
    skip_ws();
    if (eat('}')) return obj;
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '"') fail("expected a string key");
      const size_t key_pos = pos_;
      std::string key = parse_string();
      // A repeated key is an error: which of the two values a reader takes differs between
      // parsers, so a file that says two things says neither.
      if (!seen.insert(key).second) {
        pos_ = key_pos;
        fail("duplicate key \"" + key + "\"");
      }
      skip_ws();
      if (!eat(':')) fail("expected ':' after an object key");
      skip_ws();
      obj.append(std::move(key), parse_value(depth + 1));
      skip_ws();
      if (eat(',')) continue;
      if (eat('}')) return obj;
      fail("expected ',' or '}' in an object");
    }
  }

  Json parse_array(int depth) {
    Json arr = Json::array();
    ++pos_;
    skip_ws();
    if (eat(']')) return arr;
    for (;;) {
      skip_ws();
      arr.push(parse_value(depth + 1));
      skip_ws();
      if (eat(',')) continue;
      if (eat(']')) return arr;
      fail("expected ',' or ']' in an array");
    }
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) out += char(cp);
    else if (cp < 0x800) { out += char(0xC0 | (cp >> 6)); out += char(0x80 | (cp & 0x3F)); }
    else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12)); out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18)); out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
    }
  }
  unsigned parse_hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= unsigned(c - '0');
      else if (c >= 'a' && c <= 'f') v |= unsigned(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= unsigned(c - 'A' + 10);
      else fail("invalid \\u escape");
    }
    return v;
  }
  std::string parse_string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      char c = s_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') { out += c; continue; }
      if (pos_ >= s_.size()) fail("unterminated string");
      char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = parse_hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {
            if (!(eat('\\') && eat('u'))) fail("unpaired surrogate in \\u escape");
            unsigned lo = parse_hex4();
            if (lo < 0xDC00 || lo >= 0xE000) fail("invalid surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            fail("unpaired surrogate in \\u escape");
          }
          append_utf8(out, cp);
          break;
        }
        default: fail("invalid escape in a string");
      }
    }
  }
  Json parse_number() {
    size_t start = pos_;
    eat('-');
    if (eat('0')) {
    } else if (pos_ < s_.size() && s_[pos_] >= '1' && s_[pos_] <= '9') {
      while (pos_ < s_.size() && isdigit(s_[pos_])) ++pos_;
    } else {
      fail("invalid number");
    }
    if (eat('.')) {
      if (!(pos_ < s_.size() && isdigit(s_[pos_]))) fail("invalid number");
      while (pos_ < s_.size() && isdigit(s_[pos_])) ++pos_;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (!eat('+')) eat('-');
      if (!(pos_ < s_.size() && isdigit(s_[pos_]))) fail("invalid number");
      while (pos_ < s_.size() && isdigit(s_[pos_])) ++pos_;
    }
    std::string tok = s_.substr(start, pos_ - start);
    double v = std::strtod(tok.c_str(), nullptr);
    if (!std::isfinite(v)) pos_ = start, fail("number " + tok + " is out of range (not a finite double)");
    return Json::number(v);
  }
  static bool isdigit(char c) { return c >= '0' && c <= '9'; }

  const std::string& s_;
  const std::string& what_;
  size_t pos_ = 0;
};

void dump_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += char(c);
        }
    }
  }
  out += '"';
}

}  // namespace

Json Json::parse(const std::string& text, const std::string& what) {
  return Parser(text, what).parse_document();
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  auto newline = [&](int d) {
    if (indent <= 0) return;
    out += '\n';
    out.append(size_t(d * indent), ' ');
  };
  switch (type_) {
    case Type::null: out += "null"; break;
    case Type::boolean: out += bool_ ? "true" : "false"; break;
    case Type::number: {
      char buf[32];
      // %.17g round-trips; prefer the shortest that reads back identically.
      for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, number_);
        if (std::strtod(buf, nullptr) == number_) break;
      }
      out += buf;
      break;
    }
    case Type::string: dump_string(out, string_); break;
    case Type::array: {
      // Arrays of numbers stay on one line (TF points read as rows).
      bool flat = true;
      for (auto& v : items_) flat = flat && (v.type_ == Type::number || v.type_ == Type::boolean);
      out += '[';
      for (size_t i = 0; i < items_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) newline(depth + 1);
        items_[i].dump_to(out, indent, depth + 1);
      }
      if (!flat && !items_.empty()) newline(depth);
      out += ']';
      break;
    }
    case Type::object: {
      out += '{';
      for (size_t i = 0; i < members_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        dump_string(out, members_[i].first);
        out += indent > 0 ? ": " : ":";
        members_[i].second.dump_to(out, indent, depth + 1);
      }
      if (!members_.empty()) newline(depth);
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

}  // namespace tauview
