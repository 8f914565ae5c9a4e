#include "cfear/capture/pcap_reader.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <optional>

#include "bytes.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::capture {

using datasets::SourceError;
using detail::load_be16;
using detail::load_be32;

namespace {

// One TCP segment found in a captured frame.
struct Segment {
  std::array<std::uint8_t, 16> src_ip{};
  std::array<std::uint8_t, 16> dst_ip{};
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::uint32_t seq = 0;
  std::uint8_t flags = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_captured = 0;
  std::size_t payload_missing = 0;  // cut by the snaplen
};

constexpr std::uint8_t kFin = 0x01, kSyn = 0x02, kRst = 0x04;

enum class Parse { Tcp, NotIp, NotTcp };

// Network-layer protocol carried by the frame: returns the offset of the IP header and the
// EtherType-style protocol (0x0800 IPv4, 0x86DD IPv6), or nullopt when unknown.
std::optional<std::pair<std::size_t, std::uint16_t>> link_payload(int dlt, const std::uint8_t* p,
                                                                  std::size_t n) {
  switch (dlt) {
    case DLT_EN10MB: {
      if (n < 14) return std::nullopt;
      std::size_t off = 12;
      std::uint16_t type = load_be16(p + off);
      while ((type == 0x8100 || type == 0x88A8) && n >= off + 6) {  // VLAN / QinQ tags
        off += 4;
        type = load_be16(p + off);
      }
      return std::pair{off + 2, type};
    }
    case DLT_LINUX_SLL:
      if (n < 16) return std::nullopt;
      return std::pair{std::size_t{16}, load_be16(p + 14)};
    case DLT_LINUX_SLL2:
      if (n < 20) return std::nullopt;
      return std::pair{std::size_t{20}, load_be16(p)};
    case DLT_NULL:
    case DLT_LOOP: {
      if (n < 4) return std::nullopt;
      // DLT_NULL stores the address family in the capturing host's order, DLT_LOOP in network
      // order; accept either by checking both byte orders.
      const std::uint32_t be = load_be32(p), le = detail::load_le32(p);
      const auto is = [&](std::uint32_t v) { return be == v || le == v; };
      if (is(2)) return std::pair{std::size_t{4}, std::uint16_t{0x0800}};
      if (is(10) || is(24) || is(28) || is(30)) return std::pair{std::size_t{4}, std::uint16_t{0x86DD}};
      return std::nullopt;
    }
    case DLT_RAW:
    case DLT_IPV4:
    case DLT_IPV6: {
      if (n < 1) return std::nullopt;
      const int version = p[0] >> 4;
      if (version == 4) return std::pair{std::size_t{0}, std::uint16_t{0x0800}};
      if (version == 6) return std::pair{std::size_t{0}, std::uint16_t{0x86DD}};
      return std::nullopt;
    }
    default:
      return std::nullopt;
  }
}

bool link_supported(int dlt) {
  return dlt == DLT_EN10MB || dlt == DLT_LINUX_SLL || dlt == DLT_LINUX_SLL2 || dlt == DLT_NULL ||
         dlt == DLT_LOOP || dlt == DLT_RAW || dlt == DLT_IPV4 || dlt == DLT_IPV6;
}

Parse parse_frame(int dlt, const std::uint8_t* p, std::size_t caplen, std::size_t wirelen, Segment& s) {
  const auto link = link_payload(dlt, p, caplen);
  if (!link || link->first > caplen) return Parse::NotIp;
  std::size_t off = link->first;
  std::size_t ip_end = 0;  // end of the IP datagram in frame coordinates (from the IP length)
  if (link->second == 0x0800) {
    if (caplen < off + 20 || (p[off] >> 4) != 4) return Parse::NotIp;
    const std::size_t ihl = std::size_t{p[off] & 0x0Fu} * 4;
    if (ihl < 20) return Parse::NotIp;
    if (p[off + 9] != 6) return Parse::NotTcp;
    if ((load_be16(p + off + 6) & 0x3FFF) != 0) return Parse::NotTcp;  // fragments: not handled
    std::memcpy(s.src_ip.data(), p + off + 12, 4);
    std::memcpy(s.dst_ip.data(), p + off + 16, 4);
    ip_end = off + load_be16(p + off + 2);
    off += ihl;
  } else if (link->second == 0x86DD) {
    if (caplen < off + 40 || (p[off] >> 4) != 6) return Parse::NotIp;
    if (p[off + 6] != 6) return Parse::NotTcp;  // extension headers: not handled
    std::memcpy(s.src_ip.data(), p + off + 8, 16);
    std::memcpy(s.dst_ip.data(), p + off + 24, 16);
    ip_end = off + 40 + load_be16(p + off + 4);
    off += 40;
  } else {
    return Parse::NotIp;
  }
  if (caplen < off + 20) return Parse::NotTcp;
  s.src_port = load_be16(p + off);
  s.dst_port = load_be16(p + off + 2);
  s.seq = load_be32(p + off + 4);
  const std::size_t doff = std::size_t{static_cast<unsigned>(p[off + 12] >> 4)} * 4;
  s.flags = p[off + 13];
  if (doff < 20) return Parse::NotTcp;
  const std::size_t start = off + doff;
  // Ethernet pads short frames: the IP length, not the frame length, says where data ends.
  const std::size_t end = ip_end > start ? ip_end : start;
  // A record claiming fewer bytes on the wire than it captured (corrupt; libpcap passes it
  // on) is taken at its captured length, so the payload never extends before its start.
  const std::size_t frame_end = std::min(end, std::max(wirelen, caplen));
  s.payload = p + std::min(start, caplen);
  s.payload_captured = caplen > start ? std::min(caplen, frame_end) - start : 0;
  s.payload_missing = frame_end > start ? frame_end - start - s.payload_captured : 0;
  return Parse::Tcp;
}

// A record's stamp in UNIX ns (nanosecond precision was requested, so tv_usec holds ns).
// pcapng stamps are 64-bit counts in the interface's resolution: a corrupt (or far-future) one
// can be beyond what int64 nanoseconds hold (past the year 2262), and saturates.
std::int64_t unix_ns(const timeval& ts) noexcept {
  constexpr std::int64_t kNs = 1'000'000'000;
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  const auto sec = static_cast<std::int64_t>(ts.tv_sec);
  const auto frac = static_cast<std::int64_t>(ts.tv_usec);
  if (sec > (kMax - std::max<std::int64_t>(frac, 0)) / kNs) return kMax;
  if (sec < (kMin - std::min<std::int64_t>(frac, 0)) / kNs) return kMin;
  return sec * kNs + frac;
}

}  // namespace

struct PcapReader::Impl {
  std::string path;
  std::uint16_t port = 6317;
  pcap_t* pcap = nullptr;
  int dlt = 0;
  PcapStats stats;
  std::optional<TcpReassembler> stream;
  TcpStreamStats finished_tcp;  // stats of connections already closed
  std::array<std::uint8_t, 16> client_ip{}, server_ip{};
  std::uint16_t client_port = 0;
  bool closed = false;
  bool eof = false;
  bool new_connection = false;
  std::int64_t stamp_ns = 0;

  bool same_flow(const Segment& s) const {
    return s.src_ip == server_ip && s.dst_ip == client_ip && s.dst_port == client_port;
  }
  void close_stream() {
    if (!stream) return;
    stream->flush();
  }
  void retire_stream() {
    if (!stream) return;
    const auto& t = stream->stats();
    finished_tcp.segments += t.segments;
    finished_tcp.bytes_delivered += t.bytes_delivered;
    finished_tcp.retransmitted_bytes += t.retransmitted_bytes;
    finished_tcp.out_of_order_segments += t.out_of_order_segments;
    finished_tcp.gaps += t.gaps;
    finished_tcp.gap_bytes += t.gap_bytes;
    stream.reset();
  }
};

PcapReader::PcapReader(const std::filesystem::path& path, std::uint16_t radar_port)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path.string();
  impl_->port = radar_port;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw SourceError(impl_->path + ": cannot open: " + ec.message());
  if (size == 0) throw SourceError(impl_->path + ": empty file (no pcap header)");
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  impl_->pcap = pcap_open_offline_with_tstamp_precision(impl_->path.c_str(), PCAP_TSTAMP_PRECISION_NANO,
                                                        err.data());
  if (impl_->pcap == nullptr)
    throw SourceError(impl_->path + ": not a readable pcap/pcapng capture: " + err.data());
  impl_->dlt = pcap_datalink(impl_->pcap);
  if (!link_supported(impl_->dlt)) {
    const char* name = pcap_datalink_val_to_name(impl_->dlt);
    const std::string msg = impl_->path + ": link type " + std::to_string(impl_->dlt) + " (" +
                            (name ? name : "unknown") +
                            ") is not supported (Ethernet, Linux cooked, loopback, raw IP are)";
    pcap_close(impl_->pcap);
    throw SourceError(msg);
  }
}

PcapReader::~PcapReader() {
  if (impl_ && impl_->pcap) pcap_close(impl_->pcap);
}

PcapStats PcapReader::stats() const {
  PcapStats s = impl_->stats;
  s.tcp = impl_->finished_tcp;
  if (impl_->stream) {
    const auto& t = impl_->stream->stats();
    s.tcp.segments += t.segments;
    s.tcp.bytes_delivered += t.bytes_delivered;
    s.tcp.retransmitted_bytes += t.retransmitted_bytes;
    s.tcp.out_of_order_segments += t.out_of_order_segments;
    s.tcp.gaps += t.gaps;
    s.tcp.gap_bytes += t.gap_bytes;
  }
  return s;
}

bool PcapReader::next(Chunk& out) {
  Impl& m = *impl_;
  for (;;) {
    if (m.stream) {
      std::span<const std::uint8_t> bytes;
      bool disc = false;
      if (m.stream->take(bytes, disc)) {
        out.receive_ns = m.stamp_ns;
        out.bytes = bytes;
        out.discontinuity = disc || m.new_connection;
        m.new_connection = false;
        return true;
      }
    }
    if (m.eof) {
      if (m.stats.connections == 0) {
        const auto s = m.stats;
        throw SourceError(m.path + ": no TCP data from port " + std::to_string(m.port) + " in " +
                          std::to_string(s.packets) + " packets (" + std::to_string(s.non_ip) +
                          " not IP, " + std::to_string(s.non_tcp) + " not TCP, " +
                          std::to_string(s.other_tcp) +
                          " TCP on other ports): not a capture of a Navtech radar on that port");
      }
      return false;
    }
    pcap_pkthdr* hdr = nullptr;
    const u_char* data = nullptr;
    const int rc = pcap_next_ex(m.pcap, &hdr, &data);
    if (rc == PCAP_ERROR_BREAK || rc == PCAP_ERROR) {
      if (rc == PCAP_ERROR) {
        const std::string why = pcap_geterr(m.pcap);
        if (why.find("truncated") == std::string::npos)
          throw SourceError(m.path + ": corrupt capture after packet " + std::to_string(m.stats.packets) +
                            ": " + why);
        truncation_ = m.path + ": file cut off after packet " + std::to_string(m.stats.packets) +
                      " (" + why + "); replayed the packets before it";
      }
      m.eof = true;
      m.close_stream();
      continue;
    }
    if (rc != 1) continue;
    ++m.stats.packets;
    Segment s;
    switch (parse_frame(m.dlt, data, hdr->caplen, hdr->len, s)) {
      case Parse::NotIp: ++m.stats.non_ip; continue;
      case Parse::NotTcp: ++m.stats.non_tcp; continue;
      case Parse::Tcp: break;
    }
    if (s.src_port != m.port) {
      ++m.stats.other_tcp;
      continue;
    }
    if (!m.stream || !m.same_flow(s)) {
      const bool payload_or_syn = s.payload_captured + s.payload_missing > 0 || (s.flags & kSyn);
      if (m.stream && !m.closed) {
        if (payload_or_syn) ++m.stats.ignored_connections;
        continue;
      }
      if (!payload_or_syn) continue;  // e.g. the last ACK of a finished connection
      if (m.stream) m.retire_stream();
      m.stream.emplace();
      m.server_ip = s.src_ip;
      m.client_ip = s.dst_ip;
      m.client_port = s.dst_port;
      m.closed = false;
      m.new_connection = m.stats.connections > 0;
      ++m.stats.connections;
    }
    m.stamp_ns = unix_ns(hdr->ts);
    if (s.flags & kSyn) m.stream->syn(s.seq);
    m.stream->segment(s.seq, std::span<const std::uint8_t>(s.payload, s.payload_captured), s.payload_missing);
    if (s.flags & (kFin | kRst)) {
      m.closed = true;
      m.close_stream();
    }
  }
}

}  // namespace cfear::capture
