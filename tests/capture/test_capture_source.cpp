// CaptureSource: every capture format decodes to the same scans; resync after garbage and a
// mid-stream start; reordered/duplicated packets; truncated files; clear errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/native_writer.hpp"
#include "cfear/navtech/configuration_data.hpp"
#include "colossus_stream.hpp"
#include "pcap_builder.hpp"

using namespace cfear::capture;
using cfear::datasets::OwnedScan;
using cfear::test::SynthRadar;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfear-capsrc-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
void write_native(const fs::path& p, const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  NativeWriter w(p, {});
  for (std::size_t i = 0; i < bytes.size(); i += chunk)
    w.append(static_cast<std::int64_t>(i), std::span(bytes).subspan(i, std::min(chunk, bytes.size() - i)));
}
void write_pcap(const fs::path& p, const std::vector<std::uint8_t>& bytes, std::size_t mss, bool syn = true) {
  cfear::test::PcapBuilder b(p, DLT_EN10MB);
  cfear::test::TcpFlow f;
  if (syn) b.tcp(f, 99, cfear::test::kSyn | cfear::test::kAck, nullptr, 0, 1);
  for (std::size_t i = 0; i < bytes.size(); i += mss)
    b.tcp(f, 100 + static_cast<std::uint32_t>(i), cfear::test::kAck, bytes.data() + i,
          std::min(mss, bytes.size() - i), static_cast<std::int64_t>(i) + 2);
}
void write_colraw(const fs::path& p, const std::vector<std::vector<std::uint8_t>>& msgs) {
  std::ofstream f(p, std::ios::binary);
  for (const auto& m : msgs) {
    const auto n = static_cast<std::uint32_t>(m.size());
    const char prefix[13] = {static_cast<char>(n), static_cast<char>(n >> 8), static_cast<char>(n >> 16),
                             static_cast<char>(n >> 24), static_cast<char>(m[17]), 0, 0, 0, 0, 0, 0, 0, 0};
    f.write(prefix, 13);
    f.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size()));
  }
}
// Checks that `s` is rotation `rot` of the synthetic radar, every slot valid.
void check_scan(const SynthRadar& radar, const OwnedScan& s, std::uint32_t rot) {
  REQUIRE(s.azimuths == radar.azimuths);
  REQUIRE(s.bins == radar.bins);
  CHECK(s.range_resolution_m == Approx(0.0438));
  std::size_t bad = 0;
  for (std::uint32_t a = 0; a < radar.azimuths; ++a) {
    if (!s.valid[a] || s.encoder_ticks[a] != radar.ticks(a) || s.stamp_ns[a] != radar.stamp(rot, a)) ++bad;
    for (std::uint32_t b = 0; b < radar.bins; ++b)
      if (s.bins8[a * radar.bins + b] != SynthRadar::bin_value(rot, a, b)) ++bad;
  }
  CHECK(bad == 0);
}
std::vector<OwnedScan> read_all(CaptureSource& src) {
  std::vector<OwnedScan> out;
  OwnedScan s;
  while (src.next(s)) out.push_back(s);
  return out;
}
}  // namespace

TEST_CASE("native, pcap and colraw captures of one stream give the same scans") {
  const SynthRadar radar;
  const auto msgs = radar.messages(3);
  const auto bytes = SynthRadar::concat(msgs);
  const auto native = temp_file("s.cfcap"), pcap = temp_file("s.pcap"), colraw = temp_file("s.colraw");
  write_native(native, bytes, 777);  // records cut across message boundaries
  write_pcap(pcap, bytes, 1448);
  write_colraw(colraw, msgs);
  for (const auto& [path, format] : {std::pair{native, CaptureFormat::Native}, std::pair{pcap, CaptureFormat::Pcap},
                                     std::pair{colraw, CaptureFormat::Colraw}}) {
    INFO(path);
    CaptureSource src(path);
    CHECK(src.format() == format);
    CHECK(src.sensor().azimuths == 100);
    CHECK(src.sensor().bins == 64);
    CHECK(src.sensor().encoder_size == 5600);
    CHECK(src.sensor().rotation_hz == Approx(4.0));
    const auto scans = read_all(src);
    REQUIRE(scans.size() == 3);
    for (std::uint32_t r = 0; r < 3; ++r) check_scan(radar, scans[r], r);
    CHECK(src.notes().empty());
    const auto st = src.stats();
    CHECK(st.fft_packets == 300);
    CHECK(st.configurations == 1);
    CHECK(st.other_messages == 3);
    CHECK(st.rejected == 0);
  }
}

TEST_CASE("garbage between messages is skipped and a mid-stream pcap resyncs") {
  const SynthRadar radar;
  auto msgs = radar.messages(3);
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    bytes.insert(bytes.end(), msgs[i].begin(), msgs[i].end());
    if (i % 50 == 7) bytes.insert(bytes.end(), {0x00, 0x01, 0x03, 0xAA, 0x55, 0x42});  // signature-like junk
  }
  const auto native = temp_file("garbage.cfcap");
  write_native(native, bytes, 4096);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 3);
  for (std::uint32_t r = 0; r < 3; ++r) check_scan(radar, scans[r], r);
  CHECK(src.stats().bytes_skipped > 0);

  // The pcap starts in the middle of rotation 0, inside a message, with no configuration.
  const auto clean = SynthRadar::concat(msgs);
  const std::size_t start = msgs[0].size() + msgs[1].size() + 40 * msgs[2].size() + 100;
  const auto pcap = temp_file("mid.pcap");
  CaptureOptions options;
  options.fallback_sensor.azimuths = radar.azimuths;  // what the user passes for a non-default radar
  write_pcap(pcap, std::vector<std::uint8_t>(clean.begin() + static_cast<std::ptrdiff_t>(start), clean.end()),
             1448, false);
  CaptureSource mid(pcap, options);
  CHECK(mid.sensor().bins == 64);  // from the first FFT packet
  const auto mscans = read_all(mid);
  REQUIRE(mscans.size() == 2);  // the partial first rotation is dropped
  check_scan(radar, mscans[0], 1);
  check_scan(radar, mscans[1], 2);
  CHECK(mid.stats().rotations.dropped_incomplete == 1);
  REQUIRE_FALSE(mid.notes().empty());
  CHECK_THAT(mid.notes()[0], Catch::Contains("no configuration message"));
}

TEST_CASE("reordered and duplicated packets land in their slots, missing ones are left out") {
  const SynthRadar radar;
  auto msgs = radar.messages(2);
  // rotation 0 fft messages are msgs[2..101]: swap two, duplicate one, drop one
  std::swap(msgs[10], msgs[11]);
  msgs.insert(msgs.begin() + 20, msgs[20]);
  msgs.erase(msgs.begin() + 50);  // azimuth 47 (after the insert) is lost
  const auto native = temp_file("reorder.cfcap");
  write_native(native, SynthRadar::concat(msgs), 10000);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 2);
  const OwnedScan& s = scans[0];
  // cfeard's rule: rows are the received azimuths only, in angle order (no zero-filled row).
  REQUIRE(s.azimuths + 1 == radar.azimuths);
  CHECK_FALSE(s.restart);
  for (std::uint32_t row = 0; row < s.azimuths; ++row) {
    const std::uint32_t a = row < 47 ? row : row + 1;
    CHECK(s.valid[row] == 1);
    CHECK(s.encoder_ticks[row] == radar.ticks(a));
    CHECK(s.stamp_ns[row] == radar.stamp(0, a));
    CHECK(s.bins8[row * radar.bins + 3] == SynthRadar::bin_value(0, a, 3));
  }
  check_scan(radar, scans[1], 1);
  CHECK(src.stats().rotations.duplicates == 1);
  CHECK(src.stats().rotations.out_of_order >= 1);
  CHECK(src.stats().rotations.missing_azimuths == 1);
}

TEST_CASE("a sweep-counter restart drops the partial rotation and flags the next scan restart") {
  const SynthRadar radar;
  auto msgs = radar.messages(3);
  // Rotation 1 from azimuth 50 on comes from a restarted radar: its sweep counter jumps (the
  // message index of azimuth a of rotation r is 2 + r * 101 + a).
  std::uint16_t sweep = 30000;
  for (std::uint32_t r = 1; r < 3; ++r)
    for (std::uint32_t a = r == 1 ? 50 : 0; a < radar.azimuths; ++a) msgs[2 + r * 101 + a] = radar.fft(r, a, sweep++);
  const auto native = temp_file("restart.cfcap");
  write_native(native, SynthRadar::concat(msgs), 4096);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 2);  // rotation 1 is cut by the restart: dropped
  check_scan(radar, scans[0], 0);
  CHECK_FALSE(scans[0].restart);
  check_scan(radar, scans[1], 2);
  CHECK(scans[1].restart);
  CHECK(src.stats().rotations.sweep_resets == 1);
  CHECK(src.stats().rotations.dropped_incomplete == 2);  // before and after the restart
}

TEST_CASE("16-bit FFT packets are reduced to their top 8 bits") {
  const SynthRadar radar;
  auto msgs = radar.messages(1);
  for (std::uint32_t a = 0; a < radar.azimuths; ++a)  // rotation 0 as 16-bit data
    msgs[2 + a] = radar.fft16(0, a, static_cast<std::uint16_t>(a));
  const auto native = temp_file("wide.cfcap");
  write_native(native, SynthRadar::concat(msgs), 4096);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 1);
  check_scan(radar, scans[0], 0);
  CHECK(src.stats().fft_16bit == radar.azimuths);
}

TEST_CASE("a truncated capture replays the complete rotations and notes the cut") {
  const SynthRadar radar;
  const auto bytes = SynthRadar::concat(radar.messages(3));
  const auto native = temp_file("trunc.cfcap");
  write_native(native, bytes, 1000);
  // Cut in the middle of rotation 2 (the partial last record is lost too): rotation 2 is
  // incomplete and dropped, rotations 0 and 1 replay intact.
  fs::resize_file(native, fs::file_size(native) - bytes.size() * 50 / 300);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 2);
  check_scan(radar, scans[1], 1);
  REQUIRE(src.notes().size() == 1);
  CHECK_THAT(src.notes()[0], Catch::Contains("cut off"));
  CHECK(src.stats().rotations.dropped_incomplete == 1);
}

TEST_CASE("CaptureSource refuses files that are not radar captures") {
  const auto empty = temp_file("empty.bin");
  std::ofstream(empty).close();
  CHECK_THROWS_WITH(CaptureSource(empty), Catch::Contains("empty file"));
  const auto text = temp_file("text.bin");
  std::ofstream(text) << "hello, this is not a capture at all";
  CHECK_THROWS_WITH(CaptureSource(text), Catch::Contains("not a capture this tool reads"));
  // A native capture of bytes that are not Colossus.
  const auto noise = temp_file("noise.cfcap");
  std::vector<std::uint8_t> junk(5000);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 7 + 3);
  write_native(noise, junk, 1000);
  CHECK_THROWS_WITH(CaptureSource(noise), Catch::Contains("no radar data"));
}

TEST_CASE("a configuration announcing more azimuths than the reader sizes for is refused, naming the count") {
  SynthRadar huge;
  huge.azimuths = 5000;  // above the default CaptureOptions::max_azimuths of 4096
  const auto msgs = huge.messages(1);
  const auto native = temp_file("huge.cfcap");
  write_native(native, SynthRadar::concat(msgs), 4096);
  CHECK_THROWS_WITH(CaptureSource(native), Catch::Contains("announces 5000 azimuths") &&
                                               Catch::Contains("max_azimuths"));
  CaptureOptions roomy;
  roomy.max_azimuths = 5000;
  CaptureSource src(native, roomy);
  CHECK(src.sensor().azimuths == 5000);
}

TEST_CASE("a bigger configuration mid-capture resizes the scans; oversized packets are dropped as cfeard does") {
  const SynthRadar small;
  SynthRadar big;
  big.bins = 128;
  big.t0_ns = small.stamp(2, 0);
  auto msgs = small.messages(2);
  msgs.insert(msgs.begin() + 2 + 50, big.fft(0, 50, 50));  // 128 bins while 64 are configured: dropped
  for (const auto& m : big.messages(2)) msgs.push_back(m);  // a new configuration, counters from 0
  const auto native = temp_file("resize.cfcap");
  write_native(native, SynthRadar::concat(msgs), 4096);
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 4);
  check_scan(small, scans[0], 0);
  check_scan(small, scans[1], 1);
  check_scan(big, scans[2], 0);
  check_scan(big, scans[3], 1);
  CHECK(src.stats().fft_oversized == 1);
  CHECK(src.stats().rotations.duplicates == 0);
  REQUIRE(src.notes().size() == 1);
  CHECK_THAT(src.notes()[0], Catch::Contains("configuration changed mid-capture"));
}

namespace {
// A ConfigurationData with the exact CIR204 bin size and a model name.
std::vector<std::uint8_t> cir204_protobuf(float bin_size_m) {
  cfear::navtech::ConfigurationData d;
  d.model.emplace();
  d.model->name = "CIR204-H";
  d.module_serial_number = "SN42";
  d.data_width = 8;
  d.range_resolution_metres = bin_size_m;
  std::vector<std::uint8_t> out(cfear::navtech::configuration_data_size(d));
  out.resize(cfear::navtech::encode_configuration_data(out, d));
  return out;
}
std::vector<OwnedScan> replay_with_protobuf(const SynthRadar& radar, const std::string& name, CaptureSource*& src,
                                            std::unique_ptr<CaptureSource>& holder) {
  const auto native = temp_file(name);
  write_native(native, SynthRadar::concat(radar.messages(2)), 4096);
  holder = std::make_unique<CaptureSource>(native);
  src = holder.get();
  return read_all(*src);
}
bool any_note(const CaptureSource& src, const std::string& text) {
  for (const auto& n : src.notes())
    if (n.find(text) != std::string::npos) return true;
  return false;
}
bool any_info(const CaptureSource& src, const std::string& text) {
  for (const auto& n : src.radar_info())
    if (n.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("a capture holding the ConfigurationData protobuf replays with its exact bin size and notes the radar") {
  SynthRadar radar;
  radar.bin_size = 595;  // 0.0595238 m rounded to 0.1 mm
  radar.protobuf = cir204_protobuf(0.0595238F);
  CaptureSource* src = nullptr;
  std::unique_ptr<CaptureSource> holder;
  const auto scans = replay_with_protobuf(radar, "pb.cfcap", src, holder);
  REQUIRE(scans.size() == 2);
  CHECK(scans[0].range_resolution_m == static_cast<double>(0.0595238F));
  CHECK(src->sensor().range_resolution_m == static_cast<double>(0.0595238F));
  CHECK(src->sensor().model == "CIR204-H");
  CHECK(any_info(*src, "model CIR204-H"));
  CHECK(any_info(*src, "serial SN42"));
  CHECK(any_info(*src, "from the protobuf rangeresolutionmetres"));
  CHECK(src->radar_info().size() == 1);  // one configuration, noted once
  CHECK(src->notes().empty());           // nothing wrong
}

TEST_CASE("a capture whose protobuf disagrees with the fixed bytes is noted, and the protobuf wins") {
  SynthRadar radar;  // bin_size 438
  radar.protobuf = cir204_protobuf(0.0595238F);
  CaptureSource* src = nullptr;
  std::unique_ptr<CaptureSource> holder;
  const auto scans = replay_with_protobuf(radar, "pb-disagree.cfcap", src, holder);
  REQUIRE(scans.size() == 2);
  CHECK(scans[1].range_resolution_m == static_cast<double>(0.0595238F));
  CHECK(any_note(*src, "vs bin_size 438"));
}

TEST_CASE("a capture with an undecodable protobuf uses the fixed bytes and says why") {
  SynthRadar radar;
  radar.protobuf = {0x0A, 0x05, 0x08};  // model of 5 bytes, only 1 present
  CaptureSource* src = nullptr;
  std::unique_ptr<CaptureSource> holder;
  const auto scans = replay_with_protobuf(radar, "pb-bad.cfcap", src, holder);
  REQUIRE(scans.size() == 2);
  check_scan(radar, scans[0], 0);  // 0.0438 m from the fixed bytes
  CHECK(any_note(*src, "not decodable"));
  CHECK(any_note(*src, "runs past the end"));
}

TEST_CASE("a capture begun mid-stream takes its bin count from the first FFT packet with bins") {
  // Found by fuzz_capture: an empty FFT packet first made the assumed geometry 0 bins, so every
  // later packet was dropped as oversized and the scans had no bins.
  const SynthRadar radar;
  auto msgs = radar.messages(3);
  msgs.erase(msgs.begin());  // no configuration message
  cfear::navtech::FftData empty;
  empty.sweep_counter = 40000;
  empty.azimuth = 2800;
  std::vector<std::uint8_t> e(cfear::navtech::fft_message_size(0, cfear::navtech::BinDepth::Bits8));
  e.resize(cfear::navtech::encode_fft_data(e, empty));
  REQUIRE_FALSE(e.empty());
  msgs.insert(msgs.begin(), e);
  const auto native = temp_file("empty-first.cfcap");
  write_native(native, SynthRadar::concat(msgs), 1000);
  CaptureOptions options;
  options.fallback_sensor.azimuths = radar.azimuths;
  CaptureSource src(native, options);
  CHECK(src.assumed_configuration());
  CHECK(src.sensor().bins == radar.bins);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 3);
  for (std::uint32_t r = 0; r < 3; ++r) check_scan(radar, scans[r], r);
  CHECK(src.stats().fft_packets == 301);
  CHECK(src.stats().fft_oversized == 0);

  // Only empty FFT packets: no geometry, a clear error.
  const auto only_empty = temp_file("only-empty.cfcap");
  write_native(only_empty, SynthRadar::concat({e, e}), 1000);
  CHECK_THROWS_WITH(CaptureSource(only_empty), Catch::Contains("no radar data"));
}

TEST_CASE("packets without radar time take their record's stamp and the scan stamp stays between the extremes") {
  // FFT packets with a zero NTP time are stamped with the time their bytes were received; in a
  // corrupt native capture those can be anything, and the scan's mid-sweep stamp must not
  // overflow between the two extremes.
  SynthRadar radar;
  radar.azimuths = 8;
  radar.bins = 4;
  std::vector<std::vector<std::uint8_t>> msgs{radar.configuration()};
  for (std::uint32_t a = 0; a < radar.azimuths; ++a) {
    auto m = radar.fft(0, a, static_cast<std::uint16_t>(a));
    std::fill(m.begin() + 22 + 6, m.begin() + 22 + 14, std::uint8_t{0});  // ntp seconds, split seconds
    msgs.push_back(m);
  }
  const auto native = temp_file("extreme-stamps.cfcap");
  {
    NativeWriter w(native, {});
    w.append(0, msgs[0]);
    for (std::size_t i = 1; i < msgs.size(); ++i)
      w.append(i == 1 ? std::numeric_limits<std::int64_t>::min() + 1 : std::numeric_limits<std::int64_t>::max(),
               msgs[i]);
  }
  CaptureSource src(native);
  const auto scans = read_all(src);
  REQUIRE(scans.size() == 1);
  const OwnedScan& s = scans[0];
  REQUIRE(s.azimuths == radar.azimuths);
  CHECK(s.stamp_ns.front() == std::numeric_limits<std::int64_t>::min() + 1);
  CHECK(s.stamp_ns.back() == std::numeric_limits<std::int64_t>::max());
  CHECK(s.scan_stamp_ns == 0);  // the midpoint of -(2^63 - 1) and 2^63 - 1
}
