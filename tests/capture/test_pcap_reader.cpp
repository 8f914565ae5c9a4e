// pcap/pcapng reading through libpcap: link types, IPv6, reordering, retransmission, several
// connections, snaplen cuts, and the bad files (empty, corrupt, truncated, another protocol).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "cfear/capture/pcap_reader.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "pcap_builder.hpp"

using namespace cfear::capture;
using cfear::test::PcapBuilder;
using cfear::test::TcpFlow;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfear-pcap-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
std::vector<std::uint8_t> stream(std::size_t n, std::uint8_t seed = 0) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 31 + i / 251);
  return v;
}
struct Read {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> discontinuities;
  std::vector<std::int64_t> stamps;
  std::string truncation;
  PcapStats stats;
};
Read read_all(const fs::path& p, std::uint16_t port = 6317) {
  PcapReader r(p, port);
  Read out;
  Chunk c;
  while (r.next(c)) {
    if (c.discontinuity) out.discontinuities.push_back(out.bytes.size());
    out.bytes.insert(out.bytes.end(), c.bytes.begin(), c.bytes.end());
    out.stamps.push_back(c.receive_ns);
  }
  out.truncation = r.truncation();
  out.stats = r.stats();
  return out;
}
// Writes `data` as the server→client direction of one connection in segments of `mss`, with
// the client's ACK-only packets in between (they must be ignored).
void write_connection(PcapBuilder& b, const TcpFlow& f, const std::vector<std::uint8_t>& data,
                      std::uint32_t isn, std::size_t mss, std::int64_t t0, bool syn = true, bool fin = true) {
  TcpFlow back = f;
  std::swap(back.src_ip, back.dst_ip);
  std::swap(back.src_port, back.dst_port);
  if (syn) {
    b.tcp(back, 77, cfear::test::kSyn, nullptr, 0, t0);
    b.tcp(f, isn, cfear::test::kSyn | cfear::test::kAck, nullptr, 0, t0 + 1);
  }
  std::int64_t t = t0 + 2;
  for (std::size_t i = 0; i < data.size(); i += mss) {
    b.tcp(f, isn + 1 + static_cast<std::uint32_t>(i), cfear::test::kAck | cfear::test::kPsh, data.data() + i,
          std::min(mss, data.size() - i), t++);
    b.tcp(back, 78, cfear::test::kAck, nullptr, 0, t++);
  }
  if (fin) b.tcp(f, isn + 1 + static_cast<std::uint32_t>(data.size()), cfear::test::kFin | cfear::test::kAck,
                 nullptr, 0, t);
}
}  // namespace

TEST_CASE("pcap reader rebuilds the radar stream for every supported link type") {
  const auto data = stream(20000);
  for (const int dlt : {DLT_EN10MB, DLT_LINUX_SLL, DLT_NULL, DLT_RAW}) {
    for (const bool v6 : {false, true}) {
      for (const bool ng : {false, true}) {
        INFO("dlt " << dlt << " ipv6 " << v6 << " pcapng " << ng);
        const auto p = temp_file("link.pcap");
        {
          PcapBuilder b(p, dlt, 262144, ng);
          TcpFlow f;
          f.ipv6 = v6;
          write_connection(b, f, data, 1000, 1448, 1'700'000'000'123'456'789);
        }
        const Read r = read_all(p);
        CHECK(r.bytes == data);
        CHECK(r.discontinuities.empty());
        CHECK(r.truncation.empty());
        CHECK(r.stats.connections == 1);
        CHECK(r.stats.tcp.gaps == 0);
        REQUIRE_FALSE(r.stamps.empty());
        CHECK(r.stamps.front() == 1'700'000'000'123'456'791);  // nanosecond stamps survive
      }
    }
  }
}

TEST_CASE("pcap reader reorders, drops retransmissions and ignores other traffic") {
  const auto data = stream(6000, 9);
  const auto p = temp_file("reorder.pcap");
  {
    PcapBuilder b(p, DLT_EN10MB);
    TcpFlow f;
    TcpFlow other{.src_port = 22, .dst_port = 50000};
    const auto seg = [&](std::size_t from, std::size_t to, std::int64_t t) {
      b.tcp(f, 1 + static_cast<std::uint32_t>(from), cfear::test::kAck, data.data() + from, to - from, t);
    };
    b.tcp(f, 0, cfear::test::kSyn | cfear::test::kAck, nullptr, 0, 1);
    seg(0, 1000, 2);
    b.arp(3);
    seg(2000, 3000, 4);  // early
    b.udp(f, stream(100), 5);
    seg(1000, 2000, 6);  // fills the hole
    seg(1000, 2000, 7);  // retransmission
    b.tcp(other, 5, cfear::test::kAck, stream(300).data(), 300, 8);
    seg(3000, 6000, 9);
  }
  const Read r = read_all(p);
  CHECK(r.bytes == data);
  CHECK(r.discontinuities.empty());
  CHECK(r.stats.non_ip == 1);
  CHECK(r.stats.non_tcp == 1);
  CHECK(r.stats.other_tcp == 1);
  CHECK(r.stats.tcp.out_of_order_segments == 1);
  CHECK(r.stats.tcp.retransmitted_bytes == 1000);
}

TEST_CASE("pcap reader follows a reconnection and flags the break, ignores a concurrent client") {
  const auto a = stream(3000, 1), b2 = stream(2500, 2), extra = stream(900, 3);
  const auto p = temp_file("reconnect.pcap");
  {
    PcapBuilder b(p, DLT_EN10MB);
    TcpFlow first{.dst_port = 40001}, second{.dst_port = 40002}, third{.dst_port = 40003};
    write_connection(b, first, a, 100, 1000, 10, true, false);
    b.tcp(third, 5000, cfear::test::kAck, extra.data(), extra.size(), 20);  // concurrent: ignored
    b.tcp(first, 101 + 3000, cfear::test::kRst, nullptr, 0, 30);
    write_connection(b, second, b2, 9000, 1000, 40);
  }
  const Read r = read_all(p);
  std::vector<std::uint8_t> expect = a;
  expect.insert(expect.end(), b2.begin(), b2.end());
  CHECK(r.bytes == expect);
  CHECK(r.discontinuities == std::vector<std::size_t>{3000});
  CHECK(r.stats.connections == 2);
  CHECK(r.stats.ignored_connections == 1);
}

TEST_CASE("pcap reader: mid-stream start, lost segment and snaplen cuts become discontinuities") {
  const auto data = stream(5000, 4);
  const auto p = temp_file("gaps.pcap");
  {
    PcapBuilder b(p, DLT_EN10MB, 14 + 20 + 20 + 600);  // keeps 600 payload bytes per packet
    TcpFlow f;
    b.tcp(f, 50'000, cfear::test::kAck, data.data(), 500, 1);            // no SYN: mid-stream
    b.tcp(f, 50'500, cfear::test::kAck, data.data() + 500, 1000, 2);     // cut to 600
    b.tcp(f, 51'500, cfear::test::kAck, data.data() + 1500, 500, 3);
    b.tcp(f, 52'500, cfear::test::kAck, data.data() + 2500, 500, 4);     // 2000..2500 never seen
  }
  const Read r = read_all(p);
  std::vector<std::uint8_t> expect(data.begin(), data.begin() + 1100);
  expect.insert(expect.end(), data.begin() + 1500, data.begin() + 2000);
  expect.insert(expect.end(), data.begin() + 2500, data.begin() + 3000);
  CHECK(r.bytes == expect);
  CHECK(r.discontinuities == std::vector<std::size_t>{1100, 1600});
  CHECK(r.stats.tcp.gap_bytes == 400 + 500);
}

TEST_CASE("pcap reader gives clear errors for bad files") {
  const auto empty = temp_file("empty.pcap");
  std::ofstream(empty).close();
  CHECK_THROWS_WITH(PcapReader(empty), Catch::Contains("empty file"));

  const auto text = temp_file("text.pcap");
  std::ofstream(text) << "GET / HTTP/1.1\r\nHost: example\r\n\r\n";
  CHECK_THROWS_WITH(PcapReader(text), Catch::Contains("not a readable pcap/pcapng capture"));

  CHECK_THROWS_WITH(PcapReader(temp_file("missing.pcap")), Catch::Contains("cannot open"));

  // Another protocol: HTTP on port 80 and DNS over UDP, nothing from the radar port.
  const auto web = temp_file("web.pcap");
  {
    PcapBuilder b(web, DLT_EN10MB);
    TcpFlow http{.src_port = 80, .dst_port = 41000};
    write_connection(b, http, stream(4000), 1, 1000, 1);
    b.udp(TcpFlow{.src_port = 53, .dst_port = 41001}, stream(60), 100);
  }
  {
    PcapReader r(web);
    Chunk c;
    CHECK_THROWS_WITH(r.next(c), Catch::Contains("no TCP data from port 6317") &&
                                     Catch::Contains("not a capture of a Navtech radar"));
  }
  // The same file read for port 80 works: the error was about the port, not the file.
  CHECK(read_all(web, 80).bytes == stream(4000));

  // An unsupported link type.
  const auto usb = temp_file("usb.pcap");
  {
    pcap_t* dead = pcap_open_dead(DLT_USB_LINUX, 65535);
    pcap_dumper_t* d = pcap_dump_open(dead, usb.c_str());
    pcap_dump_close(d);
    pcap_close(dead);
  }
  CHECK_THROWS_WITH(PcapReader(usb), Catch::Contains("link type") && Catch::Contains("not supported"));
}

TEST_CASE("a truncated pcap replays the packets before the cut and reports it") {
  const auto data = stream(10000, 5);
  const auto p = temp_file("trunc.pcap");
  {
    PcapBuilder b(p, DLT_EN10MB);
    write_connection(b, TcpFlow{}, data, 1, 1000, 1, true, false);
  }
  fs::resize_file(p, fs::file_size(p) - 300);  // inside the last data packet
  const Read r = read_all(p);
  CHECK(r.bytes == std::vector<std::uint8_t>(data.begin(), data.begin() + 9000));
  CHECK_THAT(r.truncation, Catch::Contains("cut off") && Catch::Contains("truncated"));
}

TEST_CASE("a record with a wire length below its captured length is read at its captured length") {
  // Found by fuzz_capture: a wire length shorter than the TCP header made the payload span run
  // backwards (a huge size, read out of bounds). libpcap passes such a record on unchanged.
  const auto data = stream(1500, 3);
  const auto p = temp_file("short-wire.pcap");
  {
    PcapBuilder b(p, DLT_EN10MB);
    write_connection(b, TcpFlow{}, data, 1, 500, 1, false, false);  // 3 segments, no SYN/FIN
  }
  std::vector<std::uint8_t> file(fs::file_size(p));
  {
    std::ifstream in(p, std::ios::binary);
    in.read(reinterpret_cast<char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  // The first record's header follows the 24-byte file header: ts_sec, ts_frac, caplen, len,
  // in the writer's byte order (the magic says which).
  const bool little = file[0] == 0xD4 || file[0] == 0x4D;
  for (const std::uint32_t wire_len : {1u, 40u}) {  // inside the link header; inside the TCP header
    INFO("wire length " << wire_len);
    for (int i = 0; i < 4; ++i)
      file[24 + 12 + static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(wire_len >> (8 * (little ? i : 3 - i)));
    {
      std::ofstream out(p, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    }
    const Read r = read_all(p);
    CHECK(r.bytes == data);  // the IP length, fully captured, says where the payload ends
    CHECK(r.discontinuities.empty());
    CHECK(r.stats.tcp.gap_bytes == 0);
  }
}

TEST_CASE("pcapng stamps beyond the int64 nanosecond range saturate") {
  // Found by fuzz_capture: a pcapng stamp in seconds of 1.7e12 overflowed the conversion to ns.
  const auto data = stream(1200, 4);
  const auto p = temp_file("far-future.pcapng");
  {
    PcapBuilder b(p, DLT_EN10MB, 262144, true);
    write_connection(b, TcpFlow{}, data, 1, 400, 1'700'000'000'000'000'000);
  }
  std::vector<std::uint8_t> file(fs::file_size(p));
  {
    std::ifstream in(p, std::ios::binary);
    in.read(reinterpret_cast<char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  // The interface's if_tsresol value (after the 28-byte section header block, the interface
  // block's 8-byte head, link type, snaplen and the option's code and length): 10^0, seconds.
  REQUIRE(file[44] == 9);
  REQUIRE(file[48] == 9);
  file[48] = 0;
  {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  const Read r = read_all(p);
  CHECK(r.bytes == data);
  REQUIRE_FALSE(r.stamps.empty());
  for (const std::int64_t s : r.stamps) CHECK(s == std::numeric_limits<std::int64_t>::max());
}
