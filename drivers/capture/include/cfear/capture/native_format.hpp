#pragma once
// The native capture format written by `cfear record` (documented in docs/captures.md):
//   file header (32 bytes, little-endian):
//     0  char[8] magic "CFEARCAP"
//     8  u32     format version (1)
//     12 u32     header length in bytes (32; readers skip unknown header bytes)
//     16 i64     start time, UNIX ns
//     24 u16     radar TCP port the bytes came from (informative)
//     26 u16     reserved (0)
//     28 u32     reserved (0)
//   then records, each:  i64 receive time (UNIX ns) | u32 length | length raw bytes
// A record holds bytes exactly as one recv() returned them, so message boundaries are not
// preserved and replays go through the same stream decoder as live data.
#include <array>
#include <cstddef>
#include <cstdint>

namespace cfear::capture::native {

inline constexpr std::array<char, 8> kMagic{'C', 'F', 'E', 'A', 'R', 'C', 'A', 'P'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::uint32_t kHeaderSize = 32;
inline constexpr std::size_t kRecordHeaderSize = 12;
// Larger records are treated as corruption (a recv() never returns this much).
inline constexpr std::uint32_t kMaxRecordBytes = 16u << 20;

struct FileHeader {
  std::uint32_t version = kVersion;
  std::uint32_t header_size = kHeaderSize;
  std::int64_t start_unix_ns = 0;
  std::uint16_t port = 6317;
};

}  // namespace cfear::capture::native
