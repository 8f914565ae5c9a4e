#pragma once
// Test helper: writes pcap files with libpcap's own dump writer from synthesised frames, so the
// reader is tested against what libpcap really produces. Frames carry IPv4/IPv6 + TCP headers
// in the chosen link-layer framing.
#include <pcap/pcap.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfear::test {

struct TcpFlow {
  std::uint32_t src_ip = 0x7F000001;  // 127.0.0.1 (server = radar)
  std::uint32_t dst_ip = 0x7F000001;
  std::uint16_t src_port = 6317;
  std::uint16_t dst_port = 40000;
  bool ipv6 = false;
};

inline constexpr std::uint8_t kFin = 0x01, kSyn = 0x02, kRst = 0x04, kPsh = 0x08, kAck = 0x10;

class PcapBuilder {
 public:
  // pcap files come from libpcap's dumper; pcapng (which libpcap cannot write) is written
  // here block by block: section header, one interface (ns resolution), enhanced packets.
  PcapBuilder(const std::filesystem::path& path, int dlt, int snaplen = 262144, bool pcapng = false)
      : dlt_(dlt), path_(path), pcapng_(pcapng) {
    snaplen_ = static_cast<std::size_t>(snaplen);
    if (pcapng_) {
      block(0x0A0D0D0A, {0x4D, 0x3C, 0x2B, 0x1A, 1, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
      std::vector<std::uint8_t> idb = {static_cast<std::uint8_t>(dlt), static_cast<std::uint8_t>(dlt >> 8), 0, 0};
      le32(idb, static_cast<std::uint32_t>(snaplen));
      idb.insert(idb.end(), {9, 0, 1, 0, 9, 0, 0, 0, 0, 0, 0, 0});  // if_tsresol = 9, end of options
      block(1, idb);
      return;
    }
    dead_ = pcap_open_dead_with_tstamp_precision(dlt, snaplen, PCAP_TSTAMP_PRECISION_NANO);
    dumper_ = pcap_dump_open(dead_, path.c_str());
    if (dumper_ == nullptr) throw std::runtime_error(pcap_geterr(dead_));
  }
  ~PcapBuilder() { close(); }
  void close() {
    if (dumper_) pcap_dump_close(dumper_);
    if (dead_) pcap_close(dead_);
    dumper_ = nullptr;
    dead_ = nullptr;
    if (pcapng_ && !ng_.empty()) {
      std::FILE* f = std::fopen(path_.c_str(), "wb");
      std::fwrite(ng_.data(), 1, ng_.size(), f);
      std::fclose(f);
      ng_.clear();
    }
  }

  // One TCP segment of `flow` with payload bytes `data`, stamped `stamp_ns`.
  void tcp(const TcpFlow& flow, std::uint32_t seq, std::uint8_t flags, const std::uint8_t* data,
           std::size_t size, std::int64_t stamp_ns) {
    std::vector<std::uint8_t> ip = ip_packet(flow, 6, tcp_header(flow, seq, flags), data, size);
    frame(ip, flow.ipv6, stamp_ns);
  }
  void tcp(const TcpFlow& flow, std::uint32_t seq, std::uint8_t flags, const std::vector<std::uint8_t>& d,
           std::int64_t stamp_ns) {
    tcp(flow, seq, flags, d.data(), d.size(), stamp_ns);
  }
  // A UDP datagram (another protocol).
  void udp(const TcpFlow& flow, const std::vector<std::uint8_t>& data, std::int64_t stamp_ns) {
    std::vector<std::uint8_t> h(8, 0);
    put16(h, 0, flow.src_port);
    put16(h, 2, flow.dst_port);
    put16(h, 4, static_cast<std::uint16_t>(8 + data.size()));
    frame(ip_packet(flow, 17, h, data.data(), data.size()), flow.ipv6, stamp_ns);
  }
  // An ARP frame (Ethernet only): neither IPv4 nor IPv6.
  void arp(std::int64_t stamp_ns) {
    std::vector<std::uint8_t> f(42, 0);
    f[12] = 0x08;
    f[13] = 0x06;
    write(f, f.size(), stamp_ns);
  }

 private:
  static void put16(std::vector<std::uint8_t>& v, std::size_t at, std::uint16_t x) {
    v[at] = static_cast<std::uint8_t>(x >> 8);
    v[at + 1] = static_cast<std::uint8_t>(x);
  }
  static void put32(std::vector<std::uint8_t>& v, std::size_t at, std::uint32_t x) {
    put16(v, at, static_cast<std::uint16_t>(x >> 16));
    put16(v, at + 2, static_cast<std::uint16_t>(x));
  }
  static std::vector<std::uint8_t> tcp_header(const TcpFlow& f, std::uint32_t seq, std::uint8_t flags) {
    std::vector<std::uint8_t> h(20, 0);
    put16(h, 0, f.src_port);
    put16(h, 2, f.dst_port);
    put32(h, 4, seq);
    put32(h, 8, 1);
    h[12] = 5 << 4;
    h[13] = flags;
    put16(h, 14, 65535);
    return h;
  }
  static std::vector<std::uint8_t> ip_packet(const TcpFlow& f, std::uint8_t proto,
                                             const std::vector<std::uint8_t>& l4,
                                             const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> p;
    if (!f.ipv6) {
      p.assign(20, 0);
      p[0] = 0x45;
      put16(p, 2, static_cast<std::uint16_t>(20 + l4.size() + size));
      p[8] = 64;
      p[9] = proto;
      put32(p, 12, f.src_ip);
      put32(p, 16, f.dst_ip);
    } else {
      p.assign(40, 0);
      p[0] = 0x60;
      put16(p, 4, static_cast<std::uint16_t>(l4.size() + size));
      p[6] = proto;
      p[7] = 64;
      p[23] = 1;  // ::1
      p[39] = 1;
    }
    p.insert(p.end(), l4.begin(), l4.end());
    p.insert(p.end(), data, data + size);
    return p;
  }
  void frame(const std::vector<std::uint8_t>& ip, bool v6, std::int64_t stamp_ns) {
    std::vector<std::uint8_t> f;
    const std::uint16_t ethertype = v6 ? 0x86DD : 0x0800;
    switch (dlt_) {
      case DLT_EN10MB:
        f.assign(14, 0);
        put16(f, 12, ethertype);
        break;
      case DLT_LINUX_SLL:
        f.assign(16, 0);
        put16(f, 0, 4);  // sent by us
        put16(f, 2, 772);
        put16(f, 14, ethertype);
        break;
      case DLT_NULL:
        f = {static_cast<std::uint8_t>(v6 ? 30 : 2), 0, 0, 0};  // host (little-endian) order
        break;
      case DLT_RAW:
        break;
      default:
        throw std::runtime_error("PcapBuilder: link type not supported");
    }
    f.insert(f.end(), ip.begin(), ip.end());
    write(f, std::min(f.size(), snaplen_), stamp_ns);
  }
  static void le32(std::vector<std::uint8_t>& v, std::uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void block(std::uint32_t type, std::vector<std::uint8_t> body) {
    while (body.size() % 4) body.push_back(0);
    const auto total = static_cast<std::uint32_t>(body.size() + 12);
    le32(ng_, type);
    le32(ng_, total);
    ng_.insert(ng_.end(), body.begin(), body.end());
    le32(ng_, total);
  }
  void write(const std::vector<std::uint8_t>& f, std::size_t caplen, std::int64_t stamp_ns) {
    if (pcapng_) {
      std::vector<std::uint8_t> epb;
      const auto ts = static_cast<std::uint64_t>(stamp_ns);
      le32(epb, 0);
      le32(epb, static_cast<std::uint32_t>(ts >> 32));
      le32(epb, static_cast<std::uint32_t>(ts));
      le32(epb, static_cast<std::uint32_t>(caplen));
      le32(epb, static_cast<std::uint32_t>(f.size()));
      epb.insert(epb.end(), f.begin(), f.begin() + static_cast<std::ptrdiff_t>(caplen));
      block(6, epb);
      return;
    }
    pcap_pkthdr h{};
    h.ts.tv_sec = static_cast<time_t>(stamp_ns / 1'000'000'000);
    h.ts.tv_usec = static_cast<suseconds_t>(stamp_ns % 1'000'000'000);  // ns precision dumper
    h.caplen = static_cast<bpf_u_int32>(caplen);
    h.len = static_cast<bpf_u_int32>(f.size());
    pcap_dump(reinterpret_cast<u_char*>(dumper_), &h, f.data());
  }

  int dlt_;
  std::filesystem::path path_;
  bool pcapng_;
  std::vector<std::uint8_t> ng_;
  std::size_t snaplen_;
  pcap_t* dead_ = nullptr;
  pcap_dumper_t* dumper_ = nullptr;
};

}  // namespace cfear::test
