// Long-run numerics of the CAN contract (issue 14 item 3): a simulated 100 km drive, packed by
// the daemon's Packer and decoded by the contract's Consumer, one set per 250 ms scan. Checks
// what a consumer receives far from the origin against the DBC's own ranges and resolutions,
// the heading wrap at +-180 deg while the vehicle circles, the position signals' saturation
// beyond their range, and stamps across the 2^31 s (2038) and 2^32 s (2106) UNIX boundaries.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "cfear/can/consumer.hpp"
#include "cfear/can/packer.hpp"
#include "dbc_parser.hpp"

using namespace cfear::can;

namespace {
constexpr std::uint32_t kDefaultBaseId = Layout{}.base_id;  // the DBC's identifiers (0x300..0x307)
}

namespace {

const cfear::test::Dbc& dbc() {
  static const cfear::test::Dbc d = cfear::test::load_dbc(CFEAR_SOURCE_DIR "/firmware_if/can/cfear.dbc");
  return d;
}

const cfear::test::DbcSignal& dbc_signal(std::uint32_t id, const char* name) {
  const auto* m = dbc().message(id);
  REQUIRE(m != nullptr);
  const auto* s = m->signal(name);
  REQUIRE(s != nullptr);
  return *s;
}

double wrap_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w > 180.0) w -= 360.0;
  if (w <= -180.0) w += 360.0;
  return w;
}

// The smallest distance between two angles in degrees.
double angle_diff_deg(double a, double b) { return std::abs(wrap_deg(a - b)); }

// Packs `in` and feeds its frames to `consumer` at `now_ns`; returns the set it completes.
std::optional<OdometrySet> round_trip(Packer& packer, Consumer& consumer, const OdometrySet& in, std::int64_t now_ns) {
  for (const Frame& f : packer.pack(in)) consumer.on_frame(f, now_ns);
  return consumer.take_set();
}

// A drive: straight legs of 2 km joined by full circles of 150 m radius turning left (the yaw,
// unwrapped, keeps growing: every circle crosses +-180 deg once), at 30 m/s, 4 scans/s.
struct Drive {
  double x = 0, y = 0, yaw = 0, distance = 0;
  double leg = 0, turned = 0;
  bool turning = false;
  static constexpr double kSpeed = 30.0, kDt = 0.25, kLeg = 2000.0, kRadius = 150.0;
  void step() {
    const double ds = kSpeed * kDt;
    if (turning) {
      const double dyaw = ds / kRadius;
      x += ds * std::cos(yaw + dyaw / 2);
      y += ds * std::sin(yaw + dyaw / 2);
      yaw += dyaw;
      turned += dyaw;
      if (turned >= 2 * std::numbers::pi) turning = false, turned = 0;
    } else {
      x += ds * std::cos(yaw);
      y += ds * std::sin(yaw);
      leg += ds;
      if (leg >= kLeg) turning = true, leg = 0;
    }
    distance += ds;
  }
};

}  // namespace

TEST_CASE("100 km drive: positions at DBC resolution far from the origin, heading wraps at +-180 deg") {
  const auto& pose_x = dbc_signal(kDefaultBaseId + 1, "PoseX");
  const auto& pose_y = dbc_signal(kDefaultBaseId + 2, "PoseY");
  const auto& yaw_sig = dbc_signal(kDefaultBaseId + 3, "Yaw");
  REQUIRE(pose_x.scale == 0.001);  // 1 mm; the bounds below follow from the DBC
  Packer packer;
  Consumer consumer;
  Drive drive;
  // Slightly off the origin and already tilted, so the drive wanders in x and y.
  drive.yaw = 0.3;
  std::int64_t stamp = 1'700'000'000'000'000'000;  // Nov 2023
  double max_pos_err = 0, max_yaw_err = 0, max_dist = 0;
  std::uint64_t wraps_seen = 0, sets = 0;
  double prev_yaw_deg = 0;
  for (std::uint32_t seq = 0; drive.distance < 100'000.0; ++seq) {
    drive.step();
    stamp += 250'000'000;
    OdometrySet in;
    in.sequence = seq;
    in.stamp_ns = stamp;
    in.x_m = drive.x;
    in.y_m = drive.y;
    in.yaw_rad = drive.yaw;  // unwrapped on purpose: the packer wraps
    in.vx_mps = Drive::kSpeed;
    in.vy_mps = 0;
    in.yaw_rate_radps = drive.turning ? Drive::kSpeed / Drive::kRadius : 0.0;
    in.state = State::Ok;
    const auto out = round_trip(packer, consumer, in, stamp);
    REQUIRE(out.has_value());
    ++sets;
    max_pos_err = std::max({max_pos_err, std::abs(out->x_m - drive.x), std::abs(out->y_m - drive.y)});
    max_dist = std::max(max_dist, std::hypot(drive.x, drive.y));
    const double yaw_deg = out->yaw_rad * 180.0 / std::numbers::pi;
    CHECK(yaw_deg > -180.0);  // (-180, 180]
    CHECK(yaw_deg <= 180.0);
    CHECK(yaw_deg >= yaw_sig.min);
    CHECK(yaw_deg <= yaw_sig.max);
    max_yaw_err = std::max(max_yaw_err, angle_diff_deg(yaw_deg, drive.yaw * 180.0 / std::numbers::pi));
    if (seq > 0 && std::abs(yaw_deg - prev_yaw_deg) > 180.0) ++wraps_seen;  // a +-180 crossing
    prev_yaw_deg = yaw_deg;
    CHECK(out->x_m >= pose_x.min);
    CHECK(out->x_m <= pose_x.max);
    CHECK(out->y_m >= pose_y.min);
    CHECK(out->y_m <= pose_y.max);
    REQUIRE(out->stamp_ns.has_value());
    CHECK(*out->stamp_ns == stamp);  // 250 ms steps are exact at 0.1 ms
  }
  INFO("sets " << sets << ", farthest " << max_dist << " m, position error " << max_pos_err << " m, yaw error "
               << max_yaw_err << " deg, wraps " << wraps_seen);
  CHECK(sets == 13'334);
  CHECK(max_dist > 10'000.0);  // really far from the origin
  CHECK(max_pos_err <= pose_x.scale / 2 + 1e-9);  // rounding to the DBC's resolution, nothing worse
  CHECK(max_yaw_err <= yaw_sig.scale / 2 + 1e-6);
  // Every time the unwrapped yaw passed an odd multiple of 180 deg the consumer saw one wrap
  // (34 in 100 km of 2 km legs and 0.94 km circles), no more (no jitter across the boundary).
  const auto crossings = [](double yaw) { return std::floor((yaw + std::numbers::pi) / (2 * std::numbers::pi)); };
  CHECK(wraps_seen == static_cast<std::uint64_t>(crossings(drive.yaw) - crossings(0.3)));
  CHECK(wraps_seen >= 33);
  CHECK(consumer.stats().counter_errors == 0);  // the 4-bit alive counters wrapped 833 times each
  CHECK(consumer.stats().bad_crc == 0);
}

TEST_CASE("positions beyond the DBC range saturate at its ends (never wrap, never read as not available)") {
  const auto& pose_x = dbc_signal(kDefaultBaseId + 1, "PoseX");
  Packer packer;
  Consumer consumer;
  std::int64_t now = 1'000'000'000;
  std::uint32_t seq = 0;
  auto send = [&](double x, double y) {
    OdometrySet in;
    in.sequence = seq++;
    in.stamp_ns = now;
    in.x_m = x;
    in.y_m = y;
    in.yaw_rad = 0;
    now += 250'000'000;
    const auto out = round_trip(packer, consumer, in, now);
    REQUIRE(out.has_value());
    return *out;
  };
  // Just inside the range: exact to the millimetre.
  auto o = send(2'147'000.123, -2'147'000.123);
  CHECK(o.x_m == Approx(2'147'000.123).margin(0.0005));
  CHECK(o.y_m == Approx(-2'147'000.123).margin(0.0005));
  // Beyond it (2147.48 km): clamped to the ends, the sign kept. The largest positive raw is
  // "not available", so the positive end is one millimetre below it.
  o = send(3.0e6, -3.0e6);
  CHECK(o.x_m == Approx(pose_x.max).margin(1e-6));
  CHECK(o.y_m == Approx(pose_x.min).margin(1e-6));
  CHECK_FALSE(std::isnan(o.x_m));
  o = send(1e300, -1e300);
  CHECK(o.x_m == Approx(pose_x.max).margin(1e-6));
  CHECK(o.y_m == Approx(pose_x.min).margin(1e-6));
  // And back in range the next set is exact again (no sticky state).
  o = send(12.345, -0.001);
  CHECK(o.x_m == Approx(12.345).margin(0.0005));
  CHECK(o.y_m == Approx(-0.001).margin(0.0005));
}

TEST_CASE("stamps survive the 2^31 s (2038) and 2^32 s (2106) UNIX boundaries at 0.1 ms") {
  const auto& stamp_sig = dbc_signal(kDefaultBaseId + 0, "Stamp");
  CHECK(stamp_sig.length == 48);
  Packer packer;
  Consumer consumer;
  std::uint32_t seq = 0;
  for (const std::int64_t boundary_s : {std::int64_t{1} << 31, std::int64_t{1} << 32}) {
    std::int64_t prev = 0;
    // From 2 s before to 2 s after, at a scan period that is not a multiple of the resolution
    // step's divisor: stamps land on odd sub-millisecond values.
    for (std::int64_t t = boundary_s * 1'000'000'000 - 2'000'000'000; t < boundary_s * 1'000'000'000 + 2'000'000'000;
         t += 249'987'650) {
      OdometrySet in;
      in.sequence = seq++;
      in.stamp_ns = t;
      in.x_m = 0;
      in.y_m = 0;
      in.yaw_rad = 0;
      const auto out = round_trip(packer, consumer, in, t);
      REQUIRE(out.has_value());
      REQUIRE(out->stamp_ns.has_value());
      INFO("boundary " << boundary_s << " s, stamp " << t << " ns, decoded " << *out->stamp_ns);
      CHECK(std::abs(*out->stamp_ns - t) <= 50'000);  // half of 0.1 ms
      CHECK(*out->stamp_ns > prev);                   // monotonic across the boundary
      CHECK(*out->stamp_ns / 1'000'000'000 >= boundary_s - 2);
      prev = *out->stamp_ns;
    }
  }
}
