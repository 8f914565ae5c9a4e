// libFuzzer target: the consumer-side CAN decoder (CRC, counters, timeouts, set assembly) and
// the unpacker. Oracles: no crash / UB / allocation; verdict counters add up; health is a pure
// function of time; delivered sets are within the contract; pack(unpack(x)) is a fixed point.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "alloc_guard.hpp"
#include "can_fuzz_input.hpp"
#include "cfear/can/consumer.hpp"
#include "cfear/can/packer.hpp"

using namespace cfear::can;

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "can fuzz oracle failed: %s\n", what);
    std::abort();
  }
}

bool within(double v, double lo, double hi) { return std::isnan(v) || (v >= lo && v <= hi); }

void check_set(const OdometrySet& s) {
  require(s.sequence < 16, "sequence is 4 bits");
  require(within(s.x_m, -2147483.648, 2147483.646), "x range");
  require(within(s.y_m, -2147483.648, 2147483.646), "y range");
  require(within(s.std_x_m, 0.0, 65.534) && within(s.std_y_m, 0.0, 65.534), "std range");
  require(within(s.vx_mps, -8388.608, 8388.606) && within(s.vy_mps, -8388.608, 8388.606), "v range");
  require(!s.stamp_ns || (*s.stamp_ns >= 0 && *s.stamp_ns <= 9'000'000'000'000'000'000LL), "stamp range");
  require(!s.correspondences || *s.correspondences <= 65534, "correspondences range");
  const auto st = static_cast<unsigned>(s.state);
  require(st <= 4 || s.state == State::NotAvailable, "state enum");
}

// pack(unpack(data)) must be stable after one normalisation step.
void check_fixed_point(MessageId id, const std::array<std::uint8_t, 8>& data) {
  OdometrySet a;
  unpack_message(id, data, a);
  const Frame f1 = pack_message(id, a, alive_counter(data), Layout{});
  OdometrySet b;
  unpack_message(id, f1.data, b);
  const Frame f2 = pack_message(id, b, alive_counter(data), Layout{});
  require(f1.data == f2.data, "pack(unpack(x)) is a fixed point");
  require(e2e_ok(id, f1.data), "packed frames carry a valid CRC");
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cfear::fuzz::install_alloc_hook();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cfear::fuzz::kCanRecordSize;
  cfear::fuzz::AllocGuard guard;
  Consumer::Config config;
  config.layout.base_id = cfear::fuzz::kCanFuzzBaseId;
  Consumer consumer(config);
  std::int64_t now = 0;
  for (std::size_t off = 0; off + kCanRecordSize <= size; off += kCanRecordSize) {
    const auto rec = cfear::fuzz::parse_record(data + off);
    Frame f;
    f.dlc = static_cast<std::uint8_t>((rec.flags & 0x0F) > 8 ? 8 : (rec.flags & 0x0F));
    f.extended = (rec.flags & 0x10) != 0;
    f.id = config.layout.base_id + rec.id_offset;
    f.data = rec.data;
    const auto id = message_of(f, config.layout);
    if (id && (rec.flags & 0x20) != 0) f.data[0] = e2e_crc(*id, f.data);
    now += static_cast<std::int64_t>(rec.time_step) * ((rec.flags & 0x40) ? 100'000'000 : 1'000'000);

    const Consumer::Verdict v = consumer.on_frame(f, now);
    require((v == Consumer::Verdict::NotOurs) == !id, "NotOurs exactly for foreign ids");
    if (id) {
      const Consumer::Health h = consumer.health(*id, now);
      if (v == Consumer::Verdict::Accepted || v == Consumer::Verdict::CounterError) {
        require(h == Consumer::Health::Valid || h == Consumer::Health::Invalid, "fresh frame not timed out");
        check_fixed_point(*id, f.data);
      }
      require(consumer.health(*id, now + 10 * config.cycle_time_ns + 1) == Consumer::Health::TimedOut ||
                  h == Consumer::Health::NeverReceived,
              "timeout after 10 cycles");
    }
    if (const auto set = consumer.take_set()) check_set(*set);
  }
  const auto& s = consumer.stats();
  require(s.frames == s.accepted + s.bad_crc + s.bad_length + s.not_ours, "verdicts add up");
  require(s.counter_errors <= s.accepted, "counter errors are accepted frames");
  return 0;
}
