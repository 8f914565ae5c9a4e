// Capture format detection from a file's first bytes, and the byte stream of any format.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/colraw_reader.hpp"
#include "cfear/capture/native_reader.hpp"
#include "cfear/capture/pcap_reader.hpp"

namespace cfear::capture {

using datasets::SourceError;

const char* to_string(CaptureFormat format) noexcept {
  switch (format) {
    case CaptureFormat::Native: return "native capture";
    case CaptureFormat::Pcap: return "pcap";
    case CaptureFormat::Colraw: return "colraw";
  }
  return "unknown";
}

CaptureFormat detect_format(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw SourceError(path.string() + ": cannot open: " + std::strerror(errno));
  std::array<std::uint8_t, 32> head{};
  const std::size_t n = std::fread(head.data(), 1, head.size(), f);
  std::fclose(f);
  if (n == 0) throw SourceError(path.string() + ": empty file");
  if (n >= 8 && std::memcmp(head.data(), "CFEARCAP", 8) == 0) return CaptureFormat::Native;
  const std::uint32_t be = (std::uint32_t{head[0]} << 24) | (std::uint32_t{head[1]} << 16) |
                           (std::uint32_t{head[2]} << 8) | head[3];
  for (const std::uint32_t magic : {0xA1B2C3D4u, 0xD4C3B2A1u, 0xA1B23C4Du, 0x4D3CB2A1u, 0x0A0D0D0Au})
    if (n >= 4 && be == magic) return CaptureFormat::Pcap;
  if (looks_like_colraw(head.data(), n)) return CaptureFormat::Colraw;
  char hex[3 * 8 + 1] = {};
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 8); ++i)
    std::snprintf(hex + 3 * i, 4, "%02x ", head[i]);
  throw SourceError(path.string() + ": not a capture this tool reads (native, pcap, pcapng, .colraw); first bytes " +
                    hex);
}

std::unique_ptr<ByteStream> open_byte_stream(const std::filesystem::path& path, std::uint16_t radar_port) {
  switch (detect_format(path)) {
    case CaptureFormat::Native: return std::make_unique<NativeReader>(path);
    case CaptureFormat::Pcap: return std::make_unique<PcapReader>(path, radar_port);
    case CaptureFormat::Colraw: return std::make_unique<ColrawReader>(path);
  }
  throw SourceError(path.string() + ": unknown capture format");
}

}  // namespace cfear::capture
