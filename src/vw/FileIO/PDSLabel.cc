// The PDS3 label parser: a tokenizer over the label text and a recursive-descent reader of
// statements and values. Every loop advances through the (capped) text, so parsing ends in
// time linear in the label size.
#include <vw/FileIO/PDSLabel.h>
#include <vw/Core/Exception.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <limits>

namespace vw {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) == std::toupper(static_cast<unsigned char>(y));
         });
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Characters that end a bare word.
bool is_delimiter(char c) {
  return is_blank(c) || c == '=' || c == '(' || c == ')' || c == '{' || c == '}' || c == ',' ||
         c == '<' || c == '>' || c == '"' || c == '\'';
}

bool is_text(char c) {
  auto const u = static_cast<unsigned char>(c);
  return u >= 0x20 && u < 0x7f;
}

enum class Tok { End, Word, String, Symbol, Unit, Equals, Open, Close, OpenSet, CloseSet, Comma };

struct Token {
  Tok type = Tok::End;
  std::string text;
  int line = 1;
};

class Parser {
public:
  Parser(std::string_view text, std::string const& source) : m_text(text), m_source(source) {}

  std::size_t parse(PDSObject& root) {
    std::vector<PDSObject*> stack{&root};
    for (;;) {
      Token t = next();
      if (t.type == Tok::End) fail(t.line, "no END statement");
      if (t.type != Tok::Word) fail(t.line, "expected a keyword, found " + describe(t));
      if (iequals(t.text, "END")) {
        if (stack.size() > 1)
          fail(t.line, stack.back()->kind + " " + stack.back()->name + " is not closed");
        // The label ends after END and the blanks and line break that follow it (the data
        // of an attached label may follow without a line break).
        std::size_t end = m_pos;
        while (end < m_text.size() && (m_text[end] == ' ' || m_text[end] == '\t')) ++end;
        if (end < m_text.size() && m_text[end] == '\r') ++end;
        if (end < m_text.size() && m_text[end] == '\n') ++end;
        return end;
      }
      if (iequals(t.text, "END_OBJECT") || iequals(t.text, "END_GROUP")) {
        std::string const kind = t.text.substr(4);
        if (stack.size() == 1 || !iequals(stack.back()->kind, kind))
          fail(t.line, t.text + " without a matching " + kind);
        if (peek().type == Tok::Equals) {
          next();
          Token n = next();
          if (n.type != Tok::Word && n.type != Tok::String)
            fail(n.line, "expected a name after " + t.text + " =, found " + describe(n));
        }
        stack.pop_back();
        continue;
      }
      Token eq = next();
      if (eq.type != Tok::Equals) fail(eq.line, "expected = after " + t.text + ", found " + describe(eq));
      if (iequals(t.text, "OBJECT") || iequals(t.text, "GROUP")) {
        Token n = next();
        if (n.type != Tok::Word && n.type != Tok::String)
          fail(n.line, "expected a name after " + t.text + " =, found " + describe(n));
        if (int(stack.size()) > PDSLabel::max_depth) fail(n.line, "objects nested too deeply");
        PDSObject child;
        child.kind = iequals(t.text, "OBJECT") ? "OBJECT" : "GROUP";
        child.name = n.text;
        stack.back()->children.push_back(std::move(child));
        stack.push_back(&stack.back()->children.back());
        continue;
      }
      stack.back()->keywords.emplace_back(t.text, value(0));
    }
  }

private:
  [[noreturn]] void fail(int line, std::string const& why) const {
    vw_throw(IOErr() << "PDS label \"" << m_source << "\": line " << line << ": " << why);
  }

  static std::string describe(Token const& t) {
    switch (t.type) {
      case Tok::End: return "the end of the label";
      case Tok::Word: return "\"" + t.text.substr(0, 40) + "\"";
      case Tok::String: return "a string";
      case Tok::Symbol: return "a symbol";
      case Tok::Unit: return "a unit";
      case Tok::Equals: return "=";
      case Tok::Open: return "(";
      case Tok::Close: return ")";
      case Tok::OpenSet: return "{";
      case Tok::CloseSet: return "}";
      case Tok::Comma: return ",";
    }
    return "?";
  }

  PDSValue value(int depth) {
    if (depth > PDSLabel::max_depth) fail(m_line, "values nested too deeply");
    Token t = next();
    PDSValue v;
    switch (t.type) {
      case Tok::Word: v.kind = PDSValue::Kind::Word; v.text = std::move(t.text); break;
      case Tok::String: v.kind = PDSValue::Kind::String; v.text = std::move(t.text); break;
      case Tok::Symbol: v.kind = PDSValue::Kind::Symbol; v.text = std::move(t.text); break;
      case Tok::Open:
      case Tok::OpenSet: {
        bool const seq = t.type == Tok::Open;
        Tok const close = seq ? Tok::Close : Tok::CloseSet;
        v.kind = seq ? PDSValue::Kind::Sequence : PDSValue::Kind::Set;
        if (peek().type == close) {
          next();
          break;
        }
        for (;;) {
          v.items.push_back(value(depth + 1));
          Token s = next();
          if (s.type == close) break;
          if (s.type != Tok::Comma)
            fail(s.line, std::string("expected , or ") + (seq ? ")" : "}") + " in a list, found " + describe(s));
        }
        break;
      }
      default: fail(t.line, "expected a value, found " + describe(t));
    }
    if (peek().type == Tok::Unit) v.unit = next().text;
    return v;
  }

  Token peek() {
    std::size_t const pos = m_pos;
    int const line = m_line;
    Token t = next();
    m_pos = pos;
    m_line = line;
    return t;
  }

  // Skips blanks and comments.
  void skip() {
    while (m_pos < m_text.size()) {
      char const c = m_text[m_pos];
      if (is_blank(c)) {
        if (c == '\n') ++m_line;
        ++m_pos;
      } else if (c == '/' && m_pos + 1 < m_text.size() && m_text[m_pos + 1] == '*') {
        int const start = m_line;
        std::size_t const close = m_text.find("*/", m_pos + 2);
        if (close == std::string_view::npos) fail(start, "unterminated comment");
        m_line += int(std::count(m_text.begin() + std::ptrdiff_t(m_pos), m_text.begin() + std::ptrdiff_t(close), '\n'));
        m_pos = close + 2;
      } else {
        return;
      }
    }
  }

  // The text between m_pos and the closing `quote`, with each line break and the blanks
  // around it folded into one space.
  std::string quoted(char quote, char const* what) {
    int const start = m_line;
    std::size_t const close = m_text.find(quote, m_pos);
    if (close == std::string_view::npos) fail(start, std::string("unterminated ") + what);
    std::string out;
    std::string_view body = m_text.substr(m_pos, close - m_pos);
    for (std::size_t i = 0; i < body.size(); ++i) {
      if (body[i] == '\r' || body[i] == '\n') {
        while (!out.empty() && (out.back() == ' ' || out.back() == '\t')) out.pop_back();
        while (i + 1 < body.size() && is_blank(body[i + 1])) ++i;
        out += ' ';
      } else {
        out += body[i];
      }
    }
    m_line = start + int(std::count(body.begin(), body.end(), '\n'));
    m_pos = close + 1;
    return out;
  }

  Token next() {
    skip();
    Token t;
    t.line = m_line;
    if (m_pos >= m_text.size()) return t;
    char const c = m_text[m_pos];
    switch (c) {
      case '=': ++m_pos; t.type = Tok::Equals; return t;
      case '(': ++m_pos; t.type = Tok::Open; return t;
      case ')': ++m_pos; t.type = Tok::Close; return t;
      case '{': ++m_pos; t.type = Tok::OpenSet; return t;
      case '}': ++m_pos; t.type = Tok::CloseSet; return t;
      case ',': ++m_pos; t.type = Tok::Comma; return t;
      case '"': ++m_pos; t.type = Tok::String; t.text = quoted('"', "string"); return t;
      case '\'': ++m_pos; t.type = Tok::Symbol; t.text = quoted('\'', "symbol"); return t;
      case '<': {
        ++m_pos;
        std::size_t const close = m_text.find('>', m_pos);
        if (close == std::string_view::npos ||
            m_text.substr(m_pos, close - m_pos).find('\n') != std::string_view::npos)
          fail(t.line, "unterminated unit <...>");
        t.type = Tok::Unit;
        t.text = std::string(m_text.substr(m_pos, close - m_pos));
        m_pos = close + 1;
        return t;
      }
      case '>': fail(t.line, "unexpected >");
      default: break;
    }
    if (!is_text(c))
      fail(m_line, "byte " + std::to_string(unsigned(static_cast<unsigned char>(c))) +
                       " outside a string: not a text label");
    t.type = Tok::Word;
    for (;;) {
      // A word ends at a delimiter, a comment or a non-text byte (the data after END may
      // follow it directly).
      std::size_t const start = m_pos;
      while (m_pos < m_text.size() && !is_delimiter(m_text[m_pos]) && is_text(m_text[m_pos]) &&
             !(m_text[m_pos] == '/' && m_pos + 1 < m_text.size() && m_text[m_pos + 1] == '*'))
        ++m_pos;
      t.text.append(m_text.substr(start, m_pos - start));
      // A word ending in '-' at the end of a line continues on the next one.
      std::size_t after = m_pos;
      while (after < m_text.size() && (m_text[after] == ' ' || m_text[after] == '\t' || m_text[after] == '\r')) ++after;
      if (t.text.size() > 1 && t.text.back() == '-' && m_pos > start && after < m_text.size() &&
          m_text[after] == '\n') {
        t.text.pop_back();
        m_pos = after + 1;
        ++m_line;
        while (m_pos < m_text.size() && (m_text[m_pos] == ' ' || m_text[m_pos] == '\t')) ++m_pos;
        if (m_pos < m_text.size() && !is_delimiter(m_text[m_pos])) continue;
      }
      break;
    }
    return t;
  }

  std::string_view m_text;
  std::string const& m_source;
  std::size_t m_pos = 0;
  int m_line = 1;
};

} // namespace

PDSValue const* PDSObject::keyword(std::string_view name) const {
  for (auto const& kv : keywords)
    if (iequals(kv.first, name)) return &kv.second;
  return nullptr;
}

PDSObject const* PDSObject::child(std::string_view name) const {
  for (auto const& c : children)
    if (iequals(c.name, name)) return &c;
  return nullptr;
}

PDSLabel::PDSLabel(std::string_view text, std::string source) : m_source(std::move(source)) {
  if (text.size() > max_label_bytes) text = text.substr(0, max_label_bytes);
  Parser p(text, m_source);
  m_end_offset = p.parse(m_root);
}

PDSObject const* PDSLabel::find_object(std::string_view path) const {
  PDSObject const* node = &m_root;
  while (node && !path.empty()) {
    std::size_t const dot = path.find('.');
    node = node->child(path.substr(0, dot));
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
  }
  return node;
}

PDSValue const* PDSLabel::find(std::string_view path) const {
  std::size_t const dot = path.rfind('.');
  PDSObject const* node = dot == std::string_view::npos ? &m_root : find_object(path.substr(0, dot));
  return node ? node->keyword(dot == std::string_view::npos ? path : path.substr(dot + 1)) : nullptr;
}

namespace {

PDSValue const& require(PDSLabel const& label, std::string_view path) {
  PDSValue const* v = label.find(path);
  if (!v) vw_throw(IOErr() << "PDS label \"" << label.source() << "\": missing keyword " << path);
  return *v;
}

std::string const& scalar_text(PDSLabel const& label, std::string_view path, char const* what) {
  PDSValue const& v = require(label, path);
  if (v.is_list())
    vw_throw(IOErr() << "PDS label \"" << label.source() << "\": " << path << " is a list, not " << what);
  return v.text;
}

} // namespace

template <> std::string PDSLabel::get<std::string>(std::string_view path) const {
  return scalar_text(*this, path, "a single value");
}

template <> int64 PDSLabel::get<int64>(std::string_view path) const {
  std::string const& text = scalar_text(*this, path, "an integer");
  auto v = parse_pds_integer(text);
  if (!v)
    vw_throw(IOErr() << "PDS label \"" << m_source << "\": " << path << " = \"" << text.substr(0, 40)
                     << "\" is not an integer");
  return *v;
}

template <> double PDSLabel::get<double>(std::string_view path) const {
  std::string const& text = scalar_text(*this, path, "a number");
  auto v = parse_pds_real(text);
  if (!v)
    vw_throw(IOErr() << "PDS label \"" << m_source << "\": " << path << " = \"" << text.substr(0, 40)
                     << "\" is not a number");
  return *v;
}

std::optional<int64> parse_pds_integer(std::string_view text) {
  bool negative = false;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  if (text.empty() || text[0] == '+' || text[0] == '-') return std::nullopt;
  int base = 10;
  std::size_t const hash = text.find('#');
  if (hash != std::string_view::npos) {
    // radix#digits#
    if (text.back() != '#' || hash == text.size() - 1) return std::nullopt;
    auto r = std::from_chars(text.data(), text.data() + hash, base);
    if (r.ec != std::errc() || r.ptr != text.data() + hash || base < 2 || base > 16) return std::nullopt;
    text = text.substr(hash + 1, text.size() - hash - 2);
    if (text.empty()) return std::nullopt;
  }
  uint64 magnitude = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), magnitude, base);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  uint64 const limit = negative ? uint64(std::numeric_limits<int64>::max()) + 1
                                : uint64(std::numeric_limits<int64>::max());
  if (magnitude > limit) {
    // Radix values are bit patterns (16#FFFFFFFF# for a missing constant): keep those up
    // to 64 bits by wrapping.
    if (base == 10 || negative) return std::nullopt;
  }
  if (negative) return magnitude == limit ? std::numeric_limits<int64>::min() : -int64(magnitude);
  return int64(magnitude);
}

std::optional<double> parse_pds_real(std::string_view text) {
  if (text.find('#') != std::string_view::npos) {
    auto i = parse_pds_integer(text);
    if (!i) return std::nullopt;
    return double(*i);
  }
  std::string_view t = text;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  double v = 0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

} // namespace vw
