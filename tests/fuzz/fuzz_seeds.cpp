// Writes the seed corpora of the fuzz targets from the golden vectors and the packer:
//   fuzz_seeds <dir>  ->  <dir>/navtech/*.bin, <dir>/can/*.bin, <dir>/configuration_data/*.bin,
//                         <dir>/health/*.bin, <dir>/capture/* (with the capture library)
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "can_fuzz_input.hpp"
#include "cfear/can/packer.hpp"
#include "cfear/navtech/encode.hpp"
#include "firmware_if/golden.hpp"
#include "firmware_if/golden_pb.hpp"

#if CFEAR_FUZZ_CAPTURE_SEEDS
#include <pcap/pcap.h>

#include <algorithm>
#include <exception>
#include <span>
#include <utility>

#include "capture/colossus_stream.hpp"
#include "capture/pcap_builder.hpp"
#include "cfear/capture/native_writer.hpp"
#endif

namespace golden = cfear::test::golden;
using Bytes = std::vector<std::uint8_t>;

namespace {
template <typename Range>
void append(Bytes& b, const Range& r) {
  b.insert(b.end(), std::begin(r), std::end(r));
}

bool write(const std::filesystem::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

Bytes session() {
  Bytes s;
  append(s, golden::kConfiguration);
  append(s, golden::kFft8);
  append(s, golden::kKeepAlive);
  append(s, golden::kFft16);
  append(s, golden::kFft8);
  return s;
}

std::vector<Bytes> navtech_seeds() {
  std::vector<Bytes> seeds;
  Bytes whole = {0x00};  // client decoder, whole input
  append(whole, session());
  seeds.push_back(whole);
  Bytes chunked = {0x03, 0x00, 0x05, 0xC8};  // chunks of 1, 21, 801 bytes
  append(chunked, session());
  seeds.push_back(chunked);
  Bytes server = {0x80};  // server decoder: client commands, version 0 and 1
  Bytes cmd(cfear::navtech::kHeaderSize);
  cfear::navtech::encode_start_fft_data(cmd, 0);
  append(server, cmd);
  append(server, golden::kConfigurationRequest);
  append(server, golden::kStopFftData);
  seeds.push_back(server);
  Bytes garbage = {0x01, 0x00};
  append(garbage, Bytes{0x00, 0x01, 0x03, 0x42});
  Bytes too_large(golden::kKeepAlive.begin(), golden::kKeepAlive.end());
  too_large[18] = 0x7F;
  append(garbage, too_large);
  append(garbage, golden::kConfiguration);
  seeds.push_back(garbage);
  for (const auto* m : {golden::kConfiguration.data(), golden::kFft8.data()}) {
    Bytes one = {0x00};
    one.insert(one.end(), m, m + (m == golden::kFft8.data() ? golden::kFft8.size() : golden::kConfiguration.size()));
    seeds.push_back(one);
  }
  return seeds;
}

std::vector<Bytes> can_seeds() {
  using namespace cfear::can;
  std::vector<Bytes> seeds;
  Packer packer(Layout{cfear::fuzz::kCanFuzzBaseId, false});
  Bytes clean;
  Bytes damaged;
  for (std::uint32_t scan = 0; scan < 4; ++scan) {
    OdometrySet s;
    s.sequence = scan;
    s.stamp_ns = 1'700'000'000'000'000'000LL + scan * 250'000'000LL;
    s.x_m = 1.5 * scan;
    s.yaw_rad = 0.01 * scan;
    s.vx_mps = 10.0;
    s.state = State::Ok;
    s.correspondences = 500;
    const FrameSet frames = packer.pack(s);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      cfear::fuzz::CanRecord r;
      r.flags = 8;
      r.id_offset = static_cast<std::uint8_t>(i);
      r.time_step = i == 0 ? 250 : 0;
      r.data = frames[i].data;
      append(clean, r.bytes());
      if (scan == 2 && i == 3) r.data[5] ^= 0x10;  // bad CRC
      if (scan == 3 && i == 1) r.flags = 6;         // short frame
      append(damaged, r.bytes());
    }
  }
  seeds.push_back(clean);
  seeds.push_back(damaged);
  cfear::fuzz::CanRecord timeout;
  timeout.flags = 8 | 0x20 | 0x40;
  timeout.time_step = 30;
  Bytes late = clean;
  append(late, timeout.bytes());
  seeds.push_back(late);
  return seeds;
}

#if CFEAR_FUZZ_CAPTURE_SEEDS
// Capture files (fuzz_capture) carrying two Colossus sessions to the radar port 6317:
//  - the golden messages (configuration, FFT 8-bit, keep-alive, FFT 16-bit, FFT 8-bit), the
//    configuration's range_in_bins lowered from 3768 to 8 so it fits the target's bin capacity;
//  - three whole rotations of a radar with 8 azimuths of 8 bins (rotation 1 partly 16-bit), so
//    that scans come out and their oracles run.
// Each as a native capture (records cut across messages), a pcap (Ethernet, IPv4, SYN to FIN),
// a pcapng (Linux cooked, IPv6) and a .colraw; and the golden session unpatched (its 3768 bins
// over the capacity: the configuration is rejected and the geometry assumed) as a native capture.
using Messages = std::vector<Bytes>;

Messages golden_session(bool small_bins) {
  Bytes config(golden::kConfiguration.begin(), golden::kConfiguration.end());
  if (small_bins) {
    config[26] = 0x00;  // range_in_bins, big-endian, after the 22-byte header and 4 bytes
    config[27] = 0x08;
  }
  return {config, Bytes(golden::kFft8.begin(), golden::kFft8.end()),
          Bytes(golden::kKeepAlive.begin(), golden::kKeepAlive.end()),
          Bytes(golden::kFft16.begin(), golden::kFft16.end()), Bytes(golden::kFft8.begin(), golden::kFft8.end())};
}

Messages small_rotations() {
  cfear::test::SynthRadar radar;
  radar.azimuths = 8;
  radar.bins = 8;
  Messages m{radar.configuration()};
  std::uint16_t sweep = 0;
  for (std::uint32_t r = 0; r < 3; ++r) {
    m.push_back(radar.keep_alive());
    for (std::uint32_t a = 0; a < radar.azimuths; ++a)
      m.push_back(r == 1 && a % 2 == 1 ? radar.fft16(r, a, sweep++) : radar.fft(r, a, sweep++));
  }
  return m;
}

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;

void write_native(const std::filesystem::path& path, const Bytes& stream) {
  cfear::capture::NativeWriter w(path, {});
  for (std::size_t i = 0; i < stream.size(); i += 100)
    w.append(kT0 + static_cast<std::int64_t>(i) * 1000,
             std::span<const std::uint8_t>(stream).subspan(i, std::min<std::size_t>(100, stream.size() - i)));
}

void write_pcap(const std::filesystem::path& path, const Bytes& stream, bool pcapng) {
  cfear::test::PcapBuilder b(path, pcapng ? DLT_LINUX_SLL : DLT_EN10MB, 262144, pcapng);
  cfear::test::TcpFlow flow;
  flow.ipv6 = pcapng;
  constexpr std::uint32_t kIsn = 1000;
  constexpr std::size_t kMss = 400;
  b.tcp(flow, kIsn, cfear::test::kSyn | cfear::test::kAck, nullptr, 0, kT0);
  for (std::size_t i = 0; i < stream.size(); i += kMss)
    b.tcp(flow, kIsn + 1 + static_cast<std::uint32_t>(i), cfear::test::kAck | cfear::test::kPsh, stream.data() + i,
          std::min(kMss, stream.size() - i), kT0 + static_cast<std::int64_t>(i) * 1000);
  b.tcp(flow, kIsn + 1 + static_cast<std::uint32_t>(stream.size()), cfear::test::kFin | cfear::test::kAck, nullptr, 0,
        kT0 + static_cast<std::int64_t>(stream.size()) * 1000);
  b.close();
}

// .colraw: per message, length u32 LE (the message size), type u8, top u32, bottom u32 (0).
Bytes colraw(const Messages& msgs) {
  Bytes out;
  for (const Bytes& m : msgs) {
    const auto n = static_cast<std::uint32_t>(m.size());
    append(out, Bytes{static_cast<std::uint8_t>(n), static_cast<std::uint8_t>(n >> 8), static_cast<std::uint8_t>(n >> 16),
                      static_cast<std::uint8_t>(n >> 24), m[17], 0, 0, 0, 0, 0, 0, 0, 0});
    append(out, m);
  }
  return out;
}

Bytes concat(const Messages& msgs) {
  Bytes out;
  for (const Bytes& m : msgs) append(out, m);
  return out;
}

// Returns the number of files written, or -1.
int capture_seeds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  int written = 0;
  try {
    for (const auto& [name, msgs] : {std::pair{"golden", golden_session(true)}, std::pair{"rotations", small_rotations()}}) {
      const std::string base = name;
      write_native(dir / (base + ".cfcap"), concat(msgs));
      write_pcap(dir / (base + ".pcap"), concat(msgs), false);
      write_pcap(dir / (base + ".pcapng"), concat(msgs), true);
      if (!write(dir / (base + ".colraw"), colraw(msgs))) return -1;
      written += 4;
    }
    write_native(dir / "golden-3768-bins.cfcap", concat(golden_session(false)));
    ++written;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seeds: %s\n", e.what());
    return -1;
  }
  return written;
}
#endif
}  // namespace

// The golden protobuf payloads, and each with one byte flipped in its middle.
std::vector<Bytes> protobuf_seeds(std::initializer_list<Bytes> goldens) {
  std::vector<Bytes> seeds;
  for (const Bytes& g : goldens) {
    seeds.push_back(g);
    Bytes flipped = g;
    flipped[flipped.size() / 2] ^= 0x40;
    seeds.push_back(flipped);
  }
  return seeds;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds <output dir>\n");
    return 2;
  }
  const std::filesystem::path root = argv[1];
  int written = 0;
  const auto pb_config = protobuf_seeds({Bytes(golden::kConfigurationDataPb.begin(), golden::kConfigurationDataPb.end()),
                                         Bytes(golden::kConfigurationDataPbShuffled.begin(),
                                               golden::kConfigurationDataPbShuffled.end())});
  const auto pb_health = protobuf_seeds({Bytes(golden::kHealthPb.begin(), golden::kHealthPb.end())});
  for (const auto& [name, seeds] : {std::pair{"navtech", navtech_seeds()}, std::pair{"can", can_seeds()},
                                    std::pair{"configuration_data", pb_config}, std::pair{"health", pb_health}}) {
    std::filesystem::create_directories(root / name);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      if (!write(root / name / ("seed-" + std::to_string(i) + ".bin"), seeds[i])) {
        std::fprintf(stderr, "fuzz_seeds: cannot write into %s\n", (root / name).c_str());
        return 1;
      }
      ++written;
    }
  }
#if CFEAR_FUZZ_CAPTURE_SEEDS
  const int captures = capture_seeds(root / "capture");
  if (captures < 0) {
    std::fprintf(stderr, "fuzz_seeds: cannot write the capture seeds into %s\n", (root / "capture").c_str());
    return 1;
  }
  written += captures;
#endif
  std::printf("fuzz_seeds: wrote %d seeds under %s\n", written, root.c_str());
  return 0;
}
