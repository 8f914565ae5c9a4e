#pragma once
// Parsing timestamps written by the many dataset tools: seconds with a fraction ("1547131046.353"),
// or integer seconds, milliseconds, microseconds or nanoseconds (told apart by magnitude).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace cfear::datasets {

// A token with a '.' is seconds (the fraction is parsed exactly to the nanosecond). An integer
// is read by magnitude: >= 1e17 ns, >= 1e14 us, >= 1e11 ms, otherwise s. nullopt if not a number.
std::optional<std::int64_t> parse_stamp_ns(std::string_view token);

// An integer with a known unit (µs for Oxford file names, ns for MulRan). nullopt if not an integer.
std::optional<std::int64_t> parse_integer(std::string_view token);

// A times file: one stamp per line (the first token of each non-empty line, see parse_stamp_ns).
// Throws SourceError naming the file and line for an unreadable file or a bad token.
std::vector<std::int64_t> read_times_file(const std::filesystem::path& file);

// Throws SourceError naming `what` and the first index where stamps do not strictly increase.
void require_increasing(const std::vector<std::int64_t>& stamps, const std::string& what);

}  // namespace cfear::datasets
