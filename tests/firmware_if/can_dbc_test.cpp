// firmware_if/can/cfear.dbc is the published contract: this test parses it and checks every
// signal against the C++ packer (geometry, scale, ranges, NA values, random round trips both ways),
// so the DBC and the code cannot drift apart.
#include <catch2/catch.hpp>

#include <clocale>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "cfear/can/packer.hpp"
#include "dbc_parser.hpp"

using namespace cfear::can;
using cfear::test::Dbc;
using cfear::test::DbcMessage;
using cfear::test::DbcSignal;
using Data = std::array<std::uint8_t, 8>;

namespace {
const Dbc& contract() {
  static const Dbc dbc = cfear::test::load_dbc(CFEAR_SOURCE_DIR "/firmware_if/can/cfear.dbc");
  return dbc;
}

// Independent bit access following the DBC's Intel layout, bit by bit.
std::uint64_t extract(const Data& d, const DbcSignal& s) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    raw |= static_cast<std::uint64_t>((static_cast<unsigned>(d[bit / 8]) >> (bit % 8)) & 1U) << i;
  }
  return raw;
}
void insert(Data& d, const DbcSignal& s, std::uint64_t raw) {
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    const auto mask = static_cast<std::uint8_t>(1U << (bit % 8));
    if ((raw >> i) & 1U) {
      d[bit / 8] = static_cast<std::uint8_t>(d[bit / 8] | mask);
    } else {
      d[bit / 8] = static_cast<std::uint8_t>(d[bit / 8] & ~mask);
    }
  }
}
std::int64_t signed_value(const DbcSignal& s, std::uint64_t raw) {
  if (s.is_signed && ((raw >> (s.length - 1)) & 1U)) return static_cast<std::int64_t>(raw | (~0ULL << s.length));
  return static_cast<std::int64_t>(raw);
}
std::uint64_t to_bits(const DbcSignal& s, std::int64_t value) {
  return static_cast<std::uint64_t>(value) & (s.length == 64 ? ~0ULL : (1ULL << s.length) - 1);
}

// How each payload signal maps to OdometrySet, in the DBC's units. Written from the DBC
// comments and units; a DBC signal without an entry here fails the test.
struct Access {
  std::function<double(const OdometrySet&)> get;
  std::function<void(OdometrySet&, double)> set;
};
constexpr double kDeg = 180.0 / std::numbers::pi;
double opt(const std::optional<std::uint32_t>& v) { return v ? static_cast<double>(*v) : std::nan(""); }

const std::map<std::string, Access>& accessors() {
  static const std::map<std::string, Access> a = {
      {"CFEAR_Time.Stamp",
       {[](const OdometrySet& s) { return s.stamp_ns ? static_cast<double>(*s.stamp_ns) * 1e-9 : std::nan(""); },
        [](OdometrySet& s, double v) { s.stamp_ns = std::llround(v * 1e4) * 100'000; }}},
      {"CFEAR_PositionX.PoseX", {[](const OdometrySet& s) { return s.x_m; }, [](OdometrySet& s, double v) { s.x_m = v; }}},
      {"CFEAR_PositionX.StdX", {[](const OdometrySet& s) { return s.std_x_m; }, [](OdometrySet& s, double v) { s.std_x_m = v; }}},
      {"CFEAR_PositionY.PoseY", {[](const OdometrySet& s) { return s.y_m; }, [](OdometrySet& s, double v) { s.y_m = v; }}},
      {"CFEAR_PositionY.StdY", {[](const OdometrySet& s) { return s.std_y_m; }, [](OdometrySet& s, double v) { s.std_y_m = v; }}},
      {"CFEAR_Heading.Yaw", {[](const OdometrySet& s) { return s.yaw_rad * kDeg; }, [](OdometrySet& s, double v) { s.yaw_rad = v / kDeg; }}},
      {"CFEAR_Heading.StdYaw", {[](const OdometrySet& s) { return s.std_yaw_rad * kDeg; }, [](OdometrySet& s, double v) { s.std_yaw_rad = v / kDeg; }}},
      {"CFEAR_Heading.YawRate", {[](const OdometrySet& s) { return s.yaw_rate_radps * kDeg; }, [](OdometrySet& s, double v) { s.yaw_rate_radps = v / kDeg; }}},
      {"CFEAR_Velocity.Vx", {[](const OdometrySet& s) { return s.vx_mps; }, [](OdometrySet& s, double v) { s.vx_mps = v; }}},
      {"CFEAR_Velocity.Vy", {[](const OdometrySet& s) { return s.vy_mps; }, [](OdometrySet& s, double v) { s.vy_mps = v; }}},
      {"CFEAR_Quality.Correspondences", {[](const OdometrySet& s) { return opt(s.correspondences); },
                                         [](OdometrySet& s, double v) { s.correspondences = static_cast<std::uint32_t>(v); }}},
      {"CFEAR_Quality.MinEigenvalue", {[](const OdometrySet& s) { return s.min_eigenvalue; }, [](OdometrySet& s, double v) { s.min_eigenvalue = v; }}},
      {"CFEAR_Status.State", {[](const OdometrySet& s) { return static_cast<double>(s.state); },
                              [](OdometrySet& s, double v) { s.state = static_cast<State>(static_cast<int>(v)); }}},
      {"CFEAR_Status.DroppedScans", {[](const OdometrySet& s) { return static_cast<double>(s.dropped_scans); },
                                     [](OdometrySet& s, double v) { s.dropped_scans = static_cast<std::uint16_t>(v); }}},
      {"CFEAR_Status.OverBudgetScans", {[](const OdometrySet& s) { return static_cast<double>(s.over_budget_scans); },
                                        [](OdometrySet& s, double v) { s.over_budget_scans = static_cast<std::uint16_t>(v); }}},
      {"CFEAR_Timing.ProcessingTime", {[](const OdometrySet& s) { return s.processing_time_s * 1e3; },
                                       [](OdometrySet& s, double v) { s.processing_time_s = v * 1e-3; }}},
      {"CFEAR_Timing.Latency", {[](const OdometrySet& s) { return s.latency_s * 1e3; }, [](OdometrySet& s, double v) { s.latency_s = v * 1e-3; }}},
      {"CFEAR_RadarHealth.RadarHealth", {[](const OdometrySet& s) { return static_cast<double>(s.radar_health); },
                                         [](OdometrySet& s, double v) { s.radar_health = static_cast<RadarHealth>(static_cast<int>(v)); }}},
      {"CFEAR_RadarHealth.Transmitting",
       {[](const OdometrySet& s) { return s.radar_transmitting ? (*s.radar_transmitting ? 1.0 : 0.0) : std::nan(""); },
        [](OdometrySet& s, double v) { s.radar_transmitting = v != 0.0; }}},
      {"CFEAR_RadarHealth.WorstField",
       {[](const OdometrySet& s) { return s.radar_worst_field ? static_cast<double>(*s.radar_worst_field) : std::nan(""); },
        [](OdometrySet& s, double v) { s.radar_worst_field = static_cast<HealthField>(static_cast<int>(v)); }}},
      {"CFEAR_RadarHealth.EncoderErrors", {[](const OdometrySet& s) { return opt(s.radar_encoder_errors); },
                                           [](OdometrySet& s, double v) { s.radar_encoder_errors = static_cast<std::uint32_t>(v); }}},
      {"CFEAR_RadarHealth.HottestTemp", {[](const OdometrySet& s) { return s.radar_hottest_c; }, [](OdometrySet& s, double v) { s.radar_hottest_c = v; }}},
      {"CFEAR_RadarRates.Rotation", {[](const OdometrySet& s) { return s.radar_rotation_hz; }, [](OdometrySet& s, double v) { s.radar_rotation_hz = v; }}},
      {"CFEAR_RadarRates.ExpectedRotation", {[](const OdometrySet& s) { return s.radar_expected_rotation_hz; },
                                             [](OdometrySet& s, double v) { s.radar_expected_rotation_hz = v; }}},
      {"CFEAR_RadarRates.PacketRate", {[](const OdometrySet& s) { return s.radar_packet_rate; }, [](OdometrySet& s, double v) { s.radar_packet_rate = v; }}},
      {"CFEAR_RadarRates.ExpectedPacketRate", {[](const OdometrySet& s) { return s.radar_expected_packet_rate; },
                                               [](OdometrySet& s, double v) { s.radar_expected_packet_rate = v; }}},
  };
  return a;
}

bool is_e2e(const std::string& name) { return name == "CRC" || name == "AliveCounter" || name == "Sequence"; }
// Signals whose values are named (a value table beyond "NotAvailable").
bool is_enumerated(const std::string& name) {
  return name == "State" || name == "RadarHealth" || name == "Transmitting" || name == "WorstField";
}

const SignalSpec* spec_for(MessageId id, const std::string& name) {
  for (const SignalSpec& s : signal_specs()) {
    if (s.message == id && name == s.name) return &s;
  }
  return nullptr;
}

// Random raw values inside the DBC's [min, max], plus both ends.
std::vector<std::int64_t> raw_samples(const DbcSignal& s, std::mt19937_64& rng) {
  if (!s.values.empty() && s.name == "State") {
    std::vector<std::int64_t> v;
    for (const auto& [raw, label] : s.values) v.push_back(raw);
    return v;
  }
  const auto lo = static_cast<std::int64_t>(std::ceil((s.min - s.offset) / s.scale - 1e-6));
  const auto hi = static_cast<std::int64_t>(std::floor((s.max - s.offset) / s.scale + 1e-6));
  std::uniform_int_distribution<std::int64_t> pick(lo, hi);
  std::vector<std::int64_t> v = {lo, hi, 0 >= lo && 0 <= hi ? 0 : lo};
  for (int i = 0; i < 200; ++i) v.push_back(pick(rng));
  return v;
}
}  // namespace

TEST_CASE("the DBC parses and lists the ten messages at base id 0x300 with cycle time and data id") {
  const Dbc& dbc = contract();
  REQUIRE(dbc.messages.size() == kMessageCount);
  CHECK(dbc.attribute_types.count("GenMsgCycleTime") == 1);
  CHECK(!dbc.comment.empty());
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const auto id = static_cast<MessageId>(i);
    const DbcMessage* m = dbc.message(0x300 + static_cast<std::uint32_t>(i));
    REQUIRE(m != nullptr);
    INFO(m->name);
    CHECK(m->name == message_name(id));
    CHECK(m->dlc == 8);
    CHECK(m->sender == "CFEARD");
    CHECK(!m->comment.empty());
    REQUIRE(m->attributes.count("GenMsgCycleTime") == 1);
    CHECK(std::stoll(m->attributes.at("GenMsgCycleTime")) == kCycleTimeMs);
    REQUIRE(m->attributes.count("E2EDataId") == 1);
    CHECK(std::stoll(m->attributes.at("E2EDataId")) == data_id(id));
  }
}

TEST_CASE("every DBC signal matches the C++ signal table, and vice versa") {
  std::size_t dbc_signals = 0;
  for (const DbcMessage& m : contract().messages) {
    const auto id = static_cast<MessageId>(m.id - 0x300);
    for (const DbcSignal& s : m.signals) {
      ++dbc_signals;
      INFO(m.name << "." << s.name);
      const SignalSpec* spec = spec_for(id, s.name);
      REQUIRE(spec != nullptr);
      CHECK(s.little_endian);
      CHECK(s.start_bit == spec->start_bit);
      CHECK(s.length == spec->length);
      CHECK(s.is_signed == spec->is_signed);
      CHECK(s.scale == spec->scale);
      CHECK(s.offset == spec->offset);
      CHECK(s.unit == spec->unit);
      CHECK(!s.comment.empty());
      CHECK(s.start_bit + s.length <= 64);
      // The DBC range lies inside what the raw bits can carry, short of "not available".
      const std::int64_t raw_lo = spec->is_signed ? -(std::int64_t{1} << (spec->length - 1)) : 0;
      std::int64_t raw_hi = spec->is_signed ? (std::int64_t{1} << (spec->length - 1)) - 1
                                            : static_cast<std::int64_t>(spec->length == 64 ? ~0ULL >> 1 : (1ULL << spec->length) - 1);
      if (spec->has_na) --raw_hi;
      CHECK(s.min >= static_cast<double>(raw_lo) * s.scale + s.offset - 1e-9);
      CHECK(s.max <= static_cast<double>(raw_hi) * s.scale + s.offset + 1e-9);
      // "Not available" is in the value table exactly when the code has one.
      if (spec->has_na) {
        const auto na = static_cast<std::int64_t>(not_available_raw(*spec));
        REQUIRE(s.values.count(na) == 1);
        CHECK(s.values.at(na) == "NotAvailable");
      } else if (!is_enumerated(s.name)) {
        CHECK(s.values.empty());
      }
    }
  }
  CHECK(dbc_signals == signal_specs().size());
}

TEST_CASE("the State value table matches the C++ enum") {
  const DbcSignal* s = contract().message(0x306)->signal("State");
  REQUIRE(s != nullptr);
  for (State st : {State::Initialising, State::Ok, State::Degraded, State::RadarLost, State::Fault,
                   State::NotAvailable}) {
    const auto raw = static_cast<std::int64_t>(st);
    REQUIRE(s->values.count(raw) == 1);
    CHECK(s->values.at(raw) == to_string(st));
  }
  CHECK(s->values.size() == 6);
}

TEST_CASE("the RadarHealth and WorstField value tables match the C++ enums") {
  const DbcSignal* h = contract().message(0x308)->signal("RadarHealth");
  REQUIRE(h != nullptr);
  for (RadarHealth v : {RadarHealth::Unhealthy, RadarHealth::Warning, RadarHealth::Healthy, RadarHealth::Unknown}) {
    const auto raw = static_cast<std::int64_t>(v);
    REQUIRE(h->values.count(raw) == 1);
    CHECK(h->values.at(raw) == to_string(v));
  }
  CHECK(h->values.size() == 4);
  const DbcSignal* w = contract().message(0x308)->signal("WorstField");
  REQUIRE(w != nullptr);
  for (std::uint8_t i = 0; i < kHealthFieldCount; ++i) {
    REQUIRE(w->values.count(i) == 1);
    CHECK(w->values.at(i) == to_string(static_cast<HealthField>(i)));
  }
  CHECK(w->values.size() == kHealthFieldCount + 1);  // and NotAvailable
  const DbcSignal* t = contract().message(0x308)->signal("Transmitting");
  REQUIRE(t != nullptr);
  CHECK(t->values.at(0) == "NO");
  CHECK(t->values.at(1) == "YES");
}

TEST_CASE("random values round-trip between the DBC definition and the packer, both ways") {
  std::mt19937_64 rng(7);
  std::size_t checked = 0;
  for (const DbcMessage& m : contract().messages) {
    const auto id = static_cast<MessageId>(m.id - 0x300);
    for (const DbcSignal& s : m.signals) {
      if (is_e2e(s.name)) continue;
      const std::string key = m.name + "." + s.name;
      INFO(key);
      REQUIRE(accessors().count(key) == 1);
      const Access& access = accessors().at(key);
      for (const std::int64_t raw : raw_samples(s, rng)) {
        INFO("raw " << raw);
        const double phys = static_cast<double>(raw) * s.scale + s.offset;
        // Code -> DBC: set the physical value, pack, read the raw bits as the DBC says.
        OdometrySet set;
        access.set(set, phys);
        const Frame f = pack_message(id, set, 0, Layout{});
        std::int64_t got = signed_value(s, extract(f.data, s));
        if (s.name == "Yaw" && raw == -18000) got = got == 18000 ? -18000 : got;  // (-180, 180]
        CHECK(got == raw);
        // DBC -> code: write raw bits as the DBC says, unpack, read the physical value.
        Data d{};
        insert(d, s, to_bits(s, raw));
        OdometrySet back;
        unpack_message(id, d, back);
        CHECK(access.get(back) == Approx(phys).epsilon(1e-12).margin(1e-9));
        ++checked;
      }
    }
  }
  CHECK(checked > 3000);
}

TEST_CASE("E2E signals sit where the DBC says: CRC, alive counter, sequence") {
  OdometrySet set;
  set.sequence = 0xA9;
  for (const DbcMessage& m : contract().messages) {
    const auto id = static_cast<MessageId>(m.id - 0x300);
    const Frame f = pack_message(id, set, 11, Layout{});
    INFO(m.name);
    CHECK(extract(f.data, *m.signal("AliveCounter")) == 11);
    CHECK(extract(f.data, *m.signal("Sequence")) == 9);
    CHECK(extract(f.data, *m.signal("CRC")) == e2e_crc(id, f.data));
  }
}

TEST_CASE("the DBC reader does not depend on the locale and rejects malformed input") {
  const char* text =
      "BO_ 100 M: 8 N\n SG_ S : 0|16@1- (0.5,-1.25) [-100.5|1e2] \"m\" X\n"
      "CM_ SG_ 100 S \"a; b\";\nVAL_ 100 S 32767 \"NotAvailable\" ;\n";
  std::setlocale(LC_NUMERIC, "de_DE.UTF-8");  // decimal comma, if installed
  const Dbc dbc = cfear::test::parse_dbc(text);
  std::setlocale(LC_NUMERIC, "C");
  REQUIRE(dbc.messages.size() == 1);
  const DbcSignal& s = dbc.messages[0].signals.at(0);
  CHECK(s.scale == 0.5);
  CHECK(s.offset == -1.25);
  CHECK(s.min == -100.5);
  CHECK(s.max == 100.0);
  CHECK(s.is_signed);
  CHECK(s.comment == "a; b");
  CHECK(s.values.at(32767) == "NotAvailable");
  CHECK_THROWS(cfear::test::parse_dbc("BO_ 100 M: 8 N\n SG_ S : 0|16@2+ (1,0) [0|1] \"\" X\n"));
  CHECK_THROWS(cfear::test::parse_dbc("BO_ 100 M: 8 N\n SG_ S : 0|16@1+ (1,0) [0|1,5] \"\" X\n"));
  CHECK_THROWS(cfear::test::parse_dbc("CM_ SG_ 5 S \"x\";\n"));
  CHECK_THROWS(cfear::test::parse_dbc("VAL_ 100 S 1 \"A\"\n"));
}
