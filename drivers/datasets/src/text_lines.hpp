#pragma once
// Small text helpers shared by the CSV/text readers (private to cfear_datasets).
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::datasets {

// Splits on any of `separators`, dropping empty tokens (so "a  b" and "a,b" both give 2).
inline std::vector<std::string_view> split_tokens(std::string_view line, std::string_view separators) {
  std::vector<std::string_view> tokens;
  std::size_t start = 0;
  while (start < line.size()) {
    const std::size_t end = line.find_first_of(separators, start);
    const std::size_t stop = end == std::string_view::npos ? line.size() : end;
    if (stop > start) tokens.push_back(line.substr(start, stop - start));
    start = stop + 1;
  }
  return tokens;
}

// Calls fn(line, 1-based line number) for every line, without the trailing '\r'.
// Throws SourceError naming the file when it cannot be opened.
template <typename Fn>
void for_each_line(const std::filesystem::path& file, Fn&& fn) {
  std::ifstream in(file);
  if (!in) throw SourceError(file.string() + ": cannot open for reading");
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    fn(std::string_view(line), number);
  }
}

// Parses a double token; throws SourceError naming `where` when it is not a finite number.
double parse_double(std::string_view token, const std::string& where);

}  // namespace cfear::datasets
