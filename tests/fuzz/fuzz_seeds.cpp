// Writes the seed corpora of the fuzz targets from the golden vectors and the packer:
//   fuzz_seeds <dir>  ->  <dir>/navtech/*.bin, <dir>/can/*.bin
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
  std::printf("fuzz_seeds: wrote %d seeds under %s\n", written, root.c_str());
  return 0;
}
