// Native capture format: round trip, truncation at every kind of cut, corruption, wrong files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <vector>

#include "cfear/capture/native_reader.hpp"
#include "cfear/capture/native_writer.hpp"
#include "cfear/datasets/radar_source.hpp"

using namespace cfear::capture;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfear-capture-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 7);
  return v;
}
void write_three(const fs::path& p) {
  NativeWriter w(p, {.start_unix_ns = 1'700'000'000'000'000'000, .port = 6317});
  w.append(100, pattern(10, 1));
  w.append(200, pattern(3000, 2));
  w.append(300, pattern(1, 3));
  CHECK(w.records() == 3);
  CHECK(w.bytes() == 3011);
}
}  // namespace

TEST_CASE("native capture round-trips records, stamps and header") {
  const auto p = temp_file("roundtrip.cfcap");
  write_three(p);
  CHECK(fs::file_size(p) == native::kHeaderSize + 3 * native::kRecordHeaderSize + 3011);
  NativeReader r(p);
  CHECK(r.header().start_unix_ns == 1'700'000'000'000'000'000);
  CHECK(r.header().port == 6317);
  Chunk c;
  REQUIRE(r.next(c));
  CHECK(c.receive_ns == 100);
  CHECK(std::vector<std::uint8_t>(c.bytes.begin(), c.bytes.end()) == pattern(10, 1));
  REQUIRE(r.next(c));
  CHECK(c.receive_ns == 200);
  CHECK(std::vector<std::uint8_t>(c.bytes.begin(), c.bytes.end()) == pattern(3000, 2));
  REQUIRE(r.next(c));
  CHECK(c.receive_ns == 300);
  CHECK_FALSE(r.next(c));
  CHECK(r.truncation().empty());
}

TEST_CASE("a truncated native capture replays every complete record and reports the cut") {
  const auto full = temp_file("full.cfcap");
  write_three(full);
  const auto size = fs::file_size(full);
  // Cut inside the last record's payload, inside its record header, and exactly between records.
  const std::uintmax_t third_start = size - native::kRecordHeaderSize - 1;
  for (const std::uintmax_t cut : {size - 1, third_start + 5, third_start}) {
    const auto p = temp_file("cut.cfcap");
    fs::copy_file(full, p, fs::copy_options::overwrite_existing);
    fs::resize_file(p, cut);
    NativeReader r(p);
    Chunk c;
    REQUIRE(r.next(c));
    REQUIRE(r.next(c));
    CHECK(c.bytes.size() == 3000);
    CHECK_FALSE(r.next(c));
    CHECK_FALSE(r.next(c));  // stays at the end
    if (cut == third_start) {
      CHECK(r.truncation().empty());  // a clean record boundary is not a cut
    } else {
      CHECK_THAT(r.truncation(), Catch::Contains("cut off") && Catch::Contains("record 3") &&
                                     Catch::Contains("2 complete records"));
    }
  }
}

TEST_CASE("native capture reader rejects empty, foreign and corrupt files with clear errors") {
  using cfear::datasets::SourceError;
  const auto empty = temp_file("empty.cfcap");
  std::ofstream(empty).close();
  CHECK_THROWS_WITH(NativeReader(empty), Catch::Contains("empty file"));

  const auto foreign = temp_file("foreign.cfcap");
  std::ofstream(foreign) << "this is just some text, long enough for a header........";
  CHECK_THROWS_WITH(NativeReader(foreign), Catch::Contains("not a native capture"));

  const auto short_header = temp_file("short.cfcap");
  write_three(short_header);
  fs::resize_file(short_header, 20);
  CHECK_THROWS_WITH(NativeReader(short_header), Catch::Contains("header cut off"));

  CHECK_THROWS_AS(NativeReader(temp_file("does-not-exist")), SourceError);

  // A record length over the limit is corruption, not a cut.
  const auto corrupt = temp_file("corrupt.cfcap");
  write_three(corrupt);
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(native::kHeaderSize + 8);
    const char huge[4] = {'\xff', '\xff', '\xff', '\x7f'};
    f.write(huge, 4);
  }
  NativeReader r(corrupt);
  Chunk c;
  CHECK_THROWS_WITH(r.next(c), Catch::Contains("corrupt record 1") && Catch::Contains("limit"));

  // An unknown version is refused.
  const auto v2 = temp_file("v2.cfcap");
  write_three(v2);
  {
    std::fstream f(v2, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    f.put(2);
  }
  CHECK_THROWS_WITH(NativeReader(v2), Catch::Contains("unsupported native capture version 2"));
}

TEST_CASE("native capture writer reports a failing write") {
  // /dev/full accepts open() and fails every write with ENOSPC.
  if (!fs::exists("/dev/full")) return;
  CHECK_THROWS_AS(NativeWriter("/dev/full", {}), std::system_error);
}
