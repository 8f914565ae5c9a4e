// libFuzzer target: the Health protobuf decoder (message type 40), and its summary.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cfear/navtech/health.hpp"
#include "protobuf_oracle.hpp"

using namespace cfear::navtech;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cfear::fuzz::install_alloc_hook();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cfear::fuzz::check_protobuf_decoder<Health>(
      std::span<const std::uint8_t>(data, size),
      [](std::span<const std::uint8_t> b, Health& h) {
        const auto e = decode_health(b, h);
        [[maybe_unused]] const HealthSummary s = summarize(h);  // must not crash on any input
        return e;
      },
      [](std::span<std::uint8_t> out, const Health& h) { return encode_health(out, h); },
      [](const Health& h, const cfear::fuzz::Within& within) {
        within(h.mac_address);
        within(h.network_state);
        for (std::uint32_t i = 0; i < h.ip_client_count && i < kMaxIpClientsKept; ++i) within(h.ip_clients[i]);
      });
  return 0;
}
