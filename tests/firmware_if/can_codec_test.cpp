// CRC-8 SAE J1850, hand-computed frames, "not available" values, saturation and identifiers.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string_view>

#include "cfear/can/crc8.hpp"
#include "cfear/can/packer.hpp"

using namespace cfear::can;
using Data = std::array<std::uint8_t, 8>;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

OdometrySet example_set() {
  OdometrySet s;
  s.sequence = 0x25;  // wire keeps 5
  s.stamp_ns = 1700000000123456789LL;
  s.x_m = -1.5;
  s.yaw_rad = 90.0 * kDeg;
  s.std_yaw_rad = 0.5 * kDeg;
  s.yaw_rate_radps = -10.0 * kDeg;
  return s;
}
}  // namespace

TEST_CASE("CRC-8 SAE J1850 check value of \"123456789\" is 0x4B") {
  constexpr std::string_view check = "123456789";
  const std::array<std::uint8_t, 9> bytes = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(check.size() == bytes.size());
  CHECK(crc8_j1850(bytes) == 0x4B);
  // Incremental use gives the same result.
  const std::uint8_t reg = crc8_j1850_update(kCrc8Init, std::span(bytes).first(4));
  CHECK((crc8_j1850_update(reg, std::span(bytes).subspan(4)) ^ kCrc8XorOut) == 0x4B);
  CHECK(crc8_j1850(std::span<const std::uint8_t>{}) == 0x00);  // 0xFF ^ 0xFF
}

TEST_CASE("hand-computed frames: heading, position x with NA std, time") {
  const Layout layout{};  // base 0x300, 11-bit
  const OdometrySet set = example_set();

  // Heading: yaw 90 deg = 9000 (28 23), std 0.5 deg = 500 (F4 01), rate -10 deg/s = -1000 (18 FC),
  // byte 1 = counter 3 | sequence 5 << 4; CRC over CF-data-id 03 CF, then bytes 1..7 = 0xAC.
  const Frame heading = pack_message(MessageId::Heading, set, 3, layout);
  CHECK(heading.id == 0x303);
  CHECK_FALSE(heading.extended);
  CHECK(heading.dlc == 8);
  CHECK(heading.data == Data{0xAC, 0x53, 0x28, 0x23, 0xF4, 0x01, 0x18, 0xFC});

  // Position x: -1.5 m = -1500 (24 FA FF FF), StdX not available (FF FF), counter 0.
  const Frame posx = pack_message(MessageId::PositionX, set, 0, layout);
  CHECK(posx.id == 0x301);
  CHECK(posx.data == Data{0xEE, 0x50, 0x24, 0xFA, 0xFF, 0xFF, 0xFF, 0xFF});

  // Time: 1700000000.123456789 s in 0.1 ms = 17000000001235 = 0x0F761EF614D3, counter 5.
  const Frame time = pack_message(MessageId::Time, set, 5, layout);
  CHECK(time.id == 0x300);
  CHECK(time.data == Data{0x69, 0x55, 0xD3, 0x14, 0xF6, 0x1E, 0x76, 0x0F});
  CHECK(e2e_ok(MessageId::Time, time.data));
  CHECK(alive_counter(time.data) == 5);
  CHECK(sequence4(time.data) == 5);
}

TEST_CASE("the CRC covers the data id: the same bytes are wrong for another message") {
  const Frame f = pack_message(MessageId::PositionX, example_set(), 0, Layout{});
  CHECK(e2e_ok(MessageId::PositionX, f.data));
  CHECK_FALSE(e2e_ok(MessageId::PositionY, f.data));
  for (std::size_t byte = 1; byte < 8; ++byte) {
    Data d = f.data;
    d[byte] ^= 0x01;
    CHECK_FALSE(e2e_ok(MessageId::PositionX, d));
  }
}

TEST_CASE("not-available values survive pack and unpack") {
  const OdometrySet empty;  // everything NaN / nullopt / NotAvailable
  OdometrySet back;
  back.x_m = 1.0;
  back.stamp_ns = 5;
  back.correspondences = 3;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    unpack_message(id, pack_message(id, empty, 0, Layout{}).data, back);
  }
  CHECK_FALSE(back.stamp_ns.has_value());
  CHECK(std::isnan(back.x_m));
  CHECK(std::isnan(back.y_m));
  CHECK(std::isnan(back.yaw_rad));
  CHECK(std::isnan(back.std_x_m));
  CHECK(std::isnan(back.std_yaw_rad));
  CHECK(std::isnan(back.vx_mps));
  CHECK(std::isnan(back.yaw_rate_radps));
  CHECK_FALSE(back.correspondences.has_value());
  CHECK(std::isnan(back.min_eigenvalue));
  CHECK(back.state == State::NotAvailable);
  CHECK(std::isnan(back.processing_time_s));
  CHECK(std::isnan(back.latency_s));
}

TEST_CASE("out-of-range values saturate short of the not-available raw") {
  OdometrySet s;
  s.vx_mps = 1e9;
  s.vy_mps = -std::numeric_limits<double>::infinity();
  s.std_x_m = 1000.0;
  s.std_y_m = -1.0;
  s.correspondences = 1'000'000;
  s.latency_s = 100.0;
  s.stamp_ns = -5;
  OdometrySet back;
  for (MessageId id : {MessageId::Velocity, MessageId::PositionX, MessageId::PositionY,
                       MessageId::Quality, MessageId::Timing, MessageId::Time}) {
    unpack_message(id, pack_message(id, s, 0, Layout{}).data, back);
  }
  CHECK(back.vx_mps == Approx(8388.606));
  CHECK(back.vy_mps == Approx(-8388.608));
  CHECK(back.std_x_m == Approx(65.534));
  CHECK(back.std_y_m == 0.0);
  CHECK(back.correspondences == 65534U);
  CHECK(back.latency_s == Approx(6.5534));
  CHECK(back.stamp_ns == 0);
}

TEST_CASE("yaw is wrapped to (-180, 180] degrees on the wire") {
  OdometrySet s;
  OdometrySet back;
  s.yaw_rad = 270.0 * kDeg;
  unpack_message(MessageId::Heading, pack_message(MessageId::Heading, s, 0, Layout{}).data, back);
  CHECK(back.yaw_rad == Approx(-90.0 * kDeg));
  s.yaw_rad = -180.0 * kDeg;
  unpack_message(MessageId::Heading, pack_message(MessageId::Heading, s, 0, Layout{}).data, back);
  CHECK(back.yaw_rad == Approx(180.0 * kDeg));
}

TEST_CASE("a whole set round-trips through the packer within wire resolution") {
  OdometrySet s = example_set();
  s.y_m = 12345.678;
  s.std_x_m = 0.012;
  s.std_y_m = 0.034;
  s.vx_mps = 27.777;
  s.vy_mps = -0.25;
  s.correspondences = 812;
  s.min_eigenvalue = 1234.5678;
  s.state = State::Degraded;
  s.dropped_scans = 65535;
  s.over_budget_scans = 7;
  s.processing_time_s = 0.01234;
  s.latency_s = 0.1803;
  Packer packer;
  const FrameSet frames = packer.pack(s);
  OdometrySet b;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    CHECK(frames[i].id == 0x300 + i);
    CHECK(alive_counter(frames[i].data) == 0);
    unpack_message(static_cast<MessageId>(i), frames[i].data, b);
  }
  CHECK(b.sequence == 5);
  CHECK(*b.stamp_ns == 1700000000123500000LL);
  CHECK(b.x_m == Approx(-1.5));
  CHECK(b.y_m == Approx(12345.678).margin(0.0005));
  CHECK(b.yaw_rad == Approx(s.yaw_rad).margin(0.005 * kDeg));
  CHECK(b.std_x_m == Approx(0.012).margin(0.0005));
  CHECK(b.vx_mps == Approx(27.777).margin(0.0005));
  CHECK(b.vy_mps == Approx(-0.25).margin(0.0005));
  CHECK(b.yaw_rate_radps == Approx(s.yaw_rate_radps).margin(0.005 * kDeg));
  CHECK(b.correspondences == 812U);
  CHECK(b.min_eigenvalue == Approx(1234.568).margin(0.0005));
  CHECK(b.state == State::Degraded);
  CHECK(b.dropped_scans == 65535);
  CHECK(b.over_budget_scans == 7);
  CHECK(b.processing_time_s == Approx(0.01234).margin(5e-6));
  CHECK(b.latency_s == Approx(0.1803).margin(5e-5));
  // The packer's alive counters advance per set and wrap at 16.
  for (int k = 1; k < 20; ++k) {
    const FrameSet next = packer.pack(s);
    CHECK(alive_counter(next[3].data) == k % 16);
  }
}

TEST_CASE("identifiers: base id, 29-bit layout, and which frames are ours") {
  const Layout ext{0x18FF1000, true};
  REQUIRE(ext.valid());
  const Frame f = pack_message(MessageId::Status, OdometrySet{}, 0, ext);
  CHECK(f.id == 0x18FF1006);
  CHECK(f.extended);
  CHECK(message_of(f, ext) == MessageId::Status);
  CHECK_FALSE(message_of(f, Layout{}).has_value());  // width differs
  Frame other = f;
  other.id = 0x18FF1000 + static_cast<std::uint32_t>(kMessageCount) - 1;
  CHECK(message_of(other, ext).has_value());  // the last message of the set
  other.id = 0x18FF1000 + static_cast<std::uint32_t>(kMessageCount);
  CHECK_FALSE(message_of(other, ext).has_value());
  other.id = 0x18FF0FFF;
  CHECK_FALSE(message_of(other, ext).has_value());

  // The set's last id must fit: 0x7FF / 0x1FFFFFFF minus kMessageCount - 1.
  constexpr auto n = static_cast<std::uint32_t>(kMessageCount);
  CHECK(Layout{0x800 - n, false}.valid());
  CHECK_FALSE(Layout{0x801 - n, false}.valid());
  CHECK_FALSE(Layout{0x20000001 - n, true}.valid());
  CHECK(Layout{0x20000000 - n, true}.valid());
}

TEST_CASE("every state and message has a name") {
  CHECK(std::string_view(to_string(State::RadarLost)) == "RADAR_LOST");
  CHECK(std::string_view(message_name(MessageId::Timing)) == "CFEAR_Timing");
  CHECK(data_id(MessageId::Timing) == 0xCF07);
}
