// libFuzzer target: the ConfigurationData protobuf decoder (configuration message, type 10).
#include <cstddef>
#include <cstdint>
#include <span>

#include "cfear/navtech/configuration_data.hpp"
#include "protobuf_oracle.hpp"

using namespace cfear::navtech;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cfear::fuzz::install_alloc_hook();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cfear::fuzz::check_protobuf_decoder<ConfigurationData>(
      std::span<const std::uint8_t>(data, size),
      [](std::span<const std::uint8_t> b, ConfigurationData& d) { return decode_configuration_data(b, d); },
      [](std::span<std::uint8_t> out, const ConfigurationData& d) { return encode_configuration_data(out, d); },
      [](const ConfigurationData& d, const cfear::fuzz::Within& within) {
        if (d.model) {
          within(d.model->name);
          within(d.model->unique_id);
          within(d.model->profile_id);
        }
        if (d.software_versions) {
          const auto& v = *d.software_versions;
          for (const auto* s : {&v.os, &v.firmware, &v.ui, &v.onboard_os, &v.onboard_firmware, &v.radar_fpga,
                                &v.analogue_board_fpga, &v.digital_board_fpga})
            within(*s);
        }
        within(d.mac_address);
        within(d.nvram_contents);
        within(d.module_serial_number);
        within(d.radar_unique_id);
        within(d.onboard_mac_address);
      });
  return 0;
}
