#pragma once
// Reads a tcpdump capture (pcap or pcapng, through libpcap) and rebuilds the byte stream the
// radar sent: TCP segments whose source port is the radar port, in sequence order. Link types:
// Ethernet (with VLAN tags), Linux cooked (v1 and v2), BSD loopback/null and raw IP; IPv4 and
// IPv6. The first radar connection in the capture is followed; when it ends (FIN/RST) the next
// one is picked up, reported as a discontinuity. Concurrent other connections are ignored.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "cfear/capture/byte_stream.hpp"
#include "cfear/capture/tcp_reassembler.hpp"

namespace cfear::capture {

struct PcapStats {
  std::uint64_t packets = 0;
  std::uint64_t non_ip = 0;           // link/network layers not understood
  std::uint64_t non_tcp = 0;
  std::uint64_t other_tcp = 0;        // TCP not from the radar port
  std::uint64_t ignored_connections = 0;  // segments of concurrent extra radar connections
  std::uint64_t connections = 0;      // radar connections followed
  TcpStreamStats tcp;                 // summed over the connections
};

class PcapReader final : public ByteStream {
 public:
  // Throws datasets::SourceError: missing/empty/corrupt file, unsupported link type.
  PcapReader(const std::filesystem::path& path, std::uint16_t radar_port = 6317);
  ~PcapReader() override;
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;

  // Throws SourceError at the end of a capture without any radar-port TCP payload.
  bool next(Chunk& out) override;
  const std::string& truncation() const noexcept override { return truncation_; }
  const char* format_name() const noexcept override { return "pcap"; }
  PcapStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string truncation_;
};

}  // namespace cfear::capture
