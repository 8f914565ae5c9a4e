#include "dbc_parser.hpp"

#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cfear::test {
namespace {

struct Token {
  enum Kind { Ident, Number, String, Punct } kind;
  std::string text;
};

// Splits one statement into tokens. A sign directly followed by a digit starts a number.
std::vector<Token> tokenize(std::string_view s, int line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '"') {
      const std::size_t end = s.find('"', i + 1);
      if (end == std::string_view::npos) throw std::runtime_error("unterminated string, line " + std::to_string(line));
      out.push_back({Token::String, std::string(s.substr(i + 1, end - i - 1))});
      i = end + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               ((c == '-' || c == '+') && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])) &&
                (out.empty() || out.back().text != "@"))) {
      std::size_t j = i + 1;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == 'e' ||
                              s[j] == 'E' || ((s[j] == '-' || s[j] == '+') && (s[j - 1] == 'e' || s[j - 1] == 'E')))) {
        ++j;
      }
      out.push_back({Token::Number, std::string(s.substr(i, j - i))});
      i = j;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i + 1;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      out.push_back({Token::Ident, std::string(s.substr(i, j - i))});
      i = j;
    } else {
      out.push_back({Token::Punct, std::string(1, c)});
      ++i;
    }
  }
  return out;
}

class Cursor {
 public:
  Cursor(std::vector<Token> tokens, int line) : t_(std::move(tokens)), line_(line) {}
  bool done() const { return i_ >= t_.size(); }
  const Token& peek() const {
    if (done()) fail("unexpected end of statement");
    return t_[i_];
  }
  std::string take(Token::Kind kind) {
    const Token& tok = peek();
    if (tok.kind != kind) fail("unexpected token '" + tok.text + "'");
    ++i_;
    return tok.text;
  }
  void expect(const char* punct) {
    const Token& tok = peek();
    if (tok.kind != Token::Punct || tok.text != punct) fail(std::string("expected '") + punct + "'");
    ++i_;
  }
  double number() { return to_double(take(Token::Number)); }
  std::int64_t integer() {
    const std::string text = take(Token::Number);
    std::int64_t v = 0;
    const char* b = text.data() + (text[0] == '+' ? 1 : 0);
    const auto [p, ec] = std::from_chars(b, text.data() + text.size(), v);
    if (ec != std::errc{} || p != text.data() + text.size()) fail("bad integer '" + text + "'");
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("DBC line " + std::to_string(line_) + ": " + what);
  }
  double to_double(const std::string& text) const {
    double v = 0.0;
    const char* b = text.data() + (text[0] == '+' ? 1 : 0);
    const auto [p, ec] = std::from_chars(b, text.data() + text.size(), v);
    if (ec != std::errc{} || p != text.data() + text.size()) fail("bad number '" + text + "'");
    return v;
  }

 private:
  std::vector<Token> t_;
  std::size_t i_ = 0;
  int line_;
};

DbcSignal parse_signal(Cursor& c) {
  DbcSignal s;
  s.name = c.take(Token::Ident);
  c.expect(":");
  s.start_bit = static_cast<unsigned>(c.integer());
  c.expect("|");
  s.length = static_cast<unsigned>(c.integer());
  c.expect("@");
  const std::int64_t order = c.integer();
  if (order != 0 && order != 1) c.fail("byte order must be 0 or 1");
  s.little_endian = order == 1;
  const std::string sign = c.take(Token::Punct);
  if (sign != "+" && sign != "-") c.fail("sign must be + or -");
  s.is_signed = sign == "-";
  c.expect("(");
  s.scale = c.number();
  c.expect(",");
  s.offset = c.number();
  c.expect(")");
  c.expect("[");
  s.min = c.number();
  c.expect("|");
  s.max = c.number();
  c.expect("]");
  s.unit = c.take(Token::String);
  while (!c.done()) {
    if (c.peek().kind == Token::Punct) {
      c.expect(",");
      continue;
    }
    s.receivers.push_back(c.take(Token::Ident));
  }
  return s;
}

DbcMessage& find(Dbc& dbc, std::int64_t id, Cursor& c) {
  for (DbcMessage& m : dbc.messages) {
    if (m.id == static_cast<std::uint32_t>(id)) return m;
  }
  c.fail("unknown message id " + std::to_string(id));
}

DbcSignal& find(DbcMessage& m, const std::string& name, Cursor& c) {
  for (DbcSignal& s : m.signals) {
    if (s.name == name) return s;
  }
  c.fail("unknown signal " + name);
}

void parse_statement(Dbc& dbc, std::string_view text, int line) {
  Cursor c(tokenize(text, line), line);
  if (c.done()) return;
  const std::string keyword = c.take(Token::Ident);
  if (keyword == "BO_") {
    DbcMessage m;
    m.id = static_cast<std::uint32_t>(c.integer());
    m.name = c.take(Token::Ident);
    c.expect(":");
    m.dlc = static_cast<unsigned>(c.integer());
    m.sender = c.take(Token::Ident);
    dbc.messages.push_back(std::move(m));
  } else if (keyword == "SG_") {
    if (dbc.messages.empty()) c.fail("SG_ before any BO_");
    dbc.messages.back().signals.push_back(parse_signal(c));
  } else if (keyword == "CM_") {
    if (c.peek().kind == Token::String) {
      dbc.comment = c.take(Token::String);
    } else {
      const std::string what = c.take(Token::Ident);
      DbcMessage& m = find(dbc, c.integer(), c);
      if (what == "BO_") {
        m.comment = c.take(Token::String);
      } else if (what == "SG_") {
        DbcSignal& s = find(m, c.take(Token::Ident), c);
        s.comment = c.take(Token::String);
      } else {
        c.fail("unsupported comment kind " + what);
      }
    }
    c.expect(";");
  } else if (keyword == "VAL_") {
    DbcMessage& m = find(dbc, c.integer(), c);
    DbcSignal& s = find(m, c.take(Token::Ident), c);
    while (c.peek().kind == Token::Number) {
      const std::int64_t raw = c.integer();
      s.values[raw] = c.take(Token::String);
    }
    c.expect(";");
  } else if (keyword == "BA_DEF_") {
    if (c.take(Token::Ident) != "BO_") c.fail("only BO_ attributes are supported");
    const std::string name = c.take(Token::String);
    std::string type;
    while (!c.done() && c.peek().text != ";") {
      if (!type.empty()) type += ' ';
      type += c.take(c.peek().kind);
    }
    dbc.attribute_types[name] = type;
  } else if (keyword == "BA_DEF_DEF_") {
    const std::string name = c.take(Token::String);
    dbc.attribute_defaults[name] = c.peek().text;
  } else if (keyword == "BA_") {
    const std::string name = c.take(Token::String);
    if (c.take(Token::Ident) != "BO_") c.fail("only BO_ attribute values are supported");
    DbcMessage& m = find(dbc, c.integer(), c);
    m.attributes[name] = c.peek().text;
  }
  // VERSION, NS_ entries, BS_, BU_ carry nothing the tests need.
}

}  // namespace

const DbcSignal* DbcMessage::signal(std::string_view wanted) const {
  for (const DbcSignal& s : signals) {
    if (s.name == wanted) return &s;
  }
  return nullptr;
}

const DbcMessage* Dbc::message(std::uint32_t wanted) const {
  for (const DbcMessage& m : messages) {
    if (m.id == wanted) return &m;
  }
  return nullptr;
}

Dbc parse_dbc(std::string_view text) {
  Dbc dbc;
  std::string statement;
  int line = 0;
  int statement_line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    std::string_view trimmed = raw;
    while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.front()))) trimmed.remove_prefix(1);
    if (statement.empty()) {
      statement_line = line;
      // BO_ and SG_ are one line each; other statements run to a ';' outside quotes.
      if (trimmed.starts_with("BO_ ") || trimmed.starts_with("SG_ ")) {
        parse_statement(dbc, trimmed, line);
        continue;
      }
      if (trimmed.empty() || trimmed.starts_with("VERSION") || trimmed.starts_with("NS_") ||
          trimmed.starts_with("BS_") || trimmed.starts_with("BU_") || raw.starts_with("\t") ||
          raw.starts_with("  ")) {
        continue;
      }
    }
    statement += std::string(raw) + "\n";
    std::size_t quotes = 0;
    for (const char ch : statement) quotes += ch == '"' ? 1 : 0;
    const std::size_t last = statement.find_last_not_of(" \t\r\n");
    if (quotes % 2 == 0 && last != std::string::npos && statement[last] == ';') {
      parse_statement(dbc, statement, statement_line);
      statement.clear();
    }
  }
  if (!statement.empty()) throw std::runtime_error("DBC: unterminated statement at line " + std::to_string(statement_line));
  return dbc;
}

Dbc load_dbc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dbc(ss.str());
}

}  // namespace cfear::test
