#pragma once
// Golden protobuf payloads written out byte by byte from the protobuf wire-format rules and the
// Navtech field numbers (docs/navtech-protocol.md) — not produced by our encoder. Shared by the
// unit tests and the fuzz seed generator. Key byte = (field_number << 3) | wire_type.
#include <array>
#include <cstddef>
#include <cstdint>

namespace cfear::test::golden {

// ConfigurationData of a CIR204-H, canonical (fields in number order, as our encoder writes):
// model {id 3, name "CIR204-H", rangeinmetres 200}, softwareversions {firmware "1.2.3"},
// moduleserialnumber "SN42", autotunevalue -1, radaruniqueid "U1", datawidth 8,
// rangeresolutionmetres 0.0595238f, radarfeatures 5.
inline constexpr std::array<std::uint8_t, 58> kConfigurationDataPb = {
    0x0A, 0x11,                          // 1 model, length-delimited, 17 bytes
    0x08, 0x03,                          //   1 id = 3 (varint)
    0x12, 0x08, 'C', 'I', 'R', '2', '0', '4', '-', 'H',  // 2 name
    0x25, 0x00, 0x00, 0x48, 0x43,        //   4 rangeinmetres = 200.0f (32-bit LE)
    0x1A, 0x07,                          // 3 softwareversions, 7 bytes
    0x12, 0x05, '1', '.', '2', '.', '3', //   2 firmware
    0x32, 0x04, 'S', 'N', '4', '2',      // 6 moduleserialnumber
    0x38, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01,  // 7 autotunevalue = -1
    0x42, 0x02, 'U', '1',                // 8 radaruniqueid
    0x48, 0x08,                          // 9 datawidth = 8
    0x55, 0x3A, 0xCF, 0x73, 0x3D,        // 10 rangeresolutionmetres = 0.0595238f
    0x58, 0x05,                          // 11 radarfeatures = autotune | non-contoured
};
// Offsets where a top-level field ends (a prefix ending there is itself a valid message).
inline constexpr std::array<std::size_t, 8> kConfigurationDataPbBoundaries = {19, 28, 34, 45, 49, 51, 56, 58};

// The same information as a radar might send it: out of order, with unknown fields of every
// wire type, a known field with the wrong wire type, and a repeated scalar (last wins).
inline constexpr std::array<std::uint8_t, 56> kConfigurationDataPbShuffled = {
    0x55, 0x00, 0x00, 0x80, 0x3F,        // 10 rangeresolutionmetres = 1.0f (overridden below)
    0x98, 0x06, 0x07,                    // field 99, varint 7 (unknown)
    0x48, 0x10,                          // 9 datawidth = 16
    0xA1, 0x06, 1, 2, 3, 4, 5, 6, 7, 8,  // field 100, 64-bit (unknown)
    0x0A, 0x0A, 0x12, 0x08, 'C', 'I', 'R', '2', '0', '4', '-', 'H',  // 1 model {name}
    0x7A, 0x02, 0xAA, 0xBB,              // field 15, length-delimited (unknown)
    0x85, 0x01, 0xDE, 0xAD, 0xBE, 0xEF,  // field 16, 32-bit (unknown)
    0x10, 0x01,                          // 2 macaddress as a varint: wrong wire type, skipped
    0x55, 0x3A, 0xCF, 0x73, 0x3D,        // 10 rangeresolutionmetres = 0.0595238f (last wins)
    0x0A, 0x02, 0x08, 0x03,              // 1 model again {id 3}: merges with the name
    0x5A, 0x01, 0x02,                    // 11 radarfeatures packed [2]
};

// Health, canonical: dietemperature {value 45.5, HEALTHY}, ambienttemperature {21.0, HEALTHY},
// rotation {4.0, WARNING}, packetrate {1600, HEALTHY}, transmitting, expectedrotation 4000,
// expectedpacketrate 1600, encodererrorcount 3, systemuptime 12.5, motorcurrent {1.5,
// UNHEALTHY}, softwareuptime 300, totaluptime 2^35, ipclients "10.0.0.2", "10.0.0.3".
inline constexpr std::array<std::uint8_t, 93> kHealthPb = {
    0x0A, 0x07, 0x1D, 0x00, 0x00, 0x36, 0x42, 0x28, 0x02,  // 1 {3 value 45.5f, 5 status 2}
    0x22, 0x07, 0x1D, 0x00, 0x00, 0xA8, 0x41, 0x28, 0x02,  // 4 {21.0f, 2}
    0x2A, 0x07, 0x1D, 0x00, 0x00, 0x80, 0x40, 0x28, 0x01,  // 5 {4.0f, 1}
    0x32, 0x07, 0x1D, 0x00, 0x00, 0xC8, 0x44, 0x28, 0x02,  // 6 {1600.0f, 2}
    0x40, 0x01,                                            // 8 transmitting = true
    0x48, 0xA0, 0x1F,                                      // 9 expectedrotation = 4000
    0x50, 0xC0, 0x0C,                                      // 10 expectedpacketrate = 1600
    0x60, 0x03,                                            // 12 encodererrorcount = 3
    0x6D, 0x00, 0x00, 0x48, 0x41,                          // 13 systemuptime = 12.5f
    0x72, 0x07, 0x1D, 0x00, 0x00, 0xC0, 0x3F, 0x28, 0x00,  // 14 motorcurrent {1.5f, 0}
    0x78, 0xAC, 0x02,                                      // 15 softwareuptime = 300
    0x80, 0x01, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01,        // 16 totaluptime = 2^35
    0x9A, 0x01, 0x08, '1', '0', '.', '0', '.', '0', '.', '2',  // 19 ipclients
    0x9A, 0x01, 0x08, '1', '0', '.', '0', '.', '0', '.', '3',  // 19 ipclients
};
inline constexpr std::array<std::size_t, 14> kHealthPbBoundaries = {9, 18, 27, 36, 38, 41, 44, 46, 51, 60, 63, 71, 82, 93};

}  // namespace cfear::test::golden
