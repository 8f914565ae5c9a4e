#pragma once
// The raw Colossus byte stream recovered from a capture file, handed out in chunks.
// Every capture format (native, pcap/pcapng, .colraw) is reduced to this, and CaptureSource
// decodes it with the firmware_if stream decoder, exactly like the live TCP driver would.
#include <cstdint>
#include <span>
#include <string>

namespace cfear::capture {

struct Chunk {
  std::int64_t receive_ns = 0;            // when the bytes arrived (0 when the format has no stamp)
  std::span<const std::uint8_t> bytes;    // valid until the next call to next()
  // True when bytes are missing before this chunk (a TCP gap, a snaplen-cut packet, a new
  // connection): the consumer must drop any partly decoded message and resynchronise.
  bool discontinuity = false;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Next chunk; false at the end of the data. Throws datasets::SourceError on corrupt input.
  virtual bool next(Chunk& out) = 0;
  // Non-empty once the reader has met a cut-off end (truncated file): says where and what was
  // lost. Data before the cut is still delivered.
  virtual const std::string& truncation() const noexcept = 0;
  // Human-readable name of the format ("native capture", "pcap", "colraw").
  virtual const char* format_name() const noexcept = 0;
};

}  // namespace cfear::capture
