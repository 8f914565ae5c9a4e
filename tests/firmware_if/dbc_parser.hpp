#pragma once
// A small Vector DBC reader for tests: messages, signals, comments, value tables and BO_
// attributes. Numbers are parsed with std::from_chars, so the result never depends on the locale.
// Throws std::runtime_error naming the line on malformed input.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace cfear::test {

struct DbcSignal {
  std::string name;
  unsigned start_bit = 0;
  unsigned length = 0;
  bool little_endian = true;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  std::string comment;
  std::map<std::int64_t, std::string> values;  // VAL_ table
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  std::string sender;
  std::vector<DbcSignal> signals;
  std::string comment;
  std::map<std::string, std::string> attributes;  // BA_ "<name>" BO_ <id> <value>

  const DbcSignal* signal(std::string_view name) const;
};

struct Dbc {
  std::vector<DbcMessage> messages;
  std::map<std::string, std::string> attribute_types;     // BA_DEF_ BO_ "<name>" <type…>
  std::map<std::string, std::string> attribute_defaults;  // BA_DEF_DEF_
  std::string comment;                                     // CM_ "<text>";

  const DbcMessage* message(std::uint32_t id) const;
};

Dbc parse_dbc(std::string_view text);
Dbc load_dbc(const std::string& path);

}  // namespace cfear::test
