#pragma once
// Test helper: rewrites a capture message by message — decoded with the firmware_if stream
// decoder, re-encoded with its encoders, each message stamped with the receive time of the
// record it completed in — so a test can drop FFT packets, jump the sweep counter (a radar
// restart) or turn packets into 16-bit data, and get a native capture of the result.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/native_writer.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"

namespace cfear::test {

struct FftEdit {
  bool drop = false;
  std::uint16_t sweep_offset = 0;  // added to this and every later packet's sweep counter
  bool wide = false;               // send as 16-bit data (the 8-bit value in the top byte)
};

// `edit(i, fft)` is asked for the i-th FFT packet (0-based). Returns how many were written.
inline std::size_t rewrite_capture(const std::filesystem::path& in, const std::filesystem::path& out,
                                   const std::function<FftEdit(std::size_t, const navtech::FftData&)>& edit) {
  namespace nt = cfear::navtech;
  auto stream = capture::open_byte_stream(in);
  nt::StreamDecoder::Limits limits = nt::StreamDecoder::Limits::client();
  limits.max_bins = 8192;
  limits.max_payload_bytes = 2 * 8192 + 64;
  nt::StreamDecoder decoder(limits);
  capture::NativeWriter writer(out, {});
  std::vector<std::uint8_t> msg, wide;
  std::size_t index = 0, written = 0;
  std::uint16_t offset = 0;
  capture::Chunk chunk;
  while (stream->next(chunk)) {
    for (std::span<const std::uint8_t> rest = chunk.bytes; !rest.empty();) {
      rest = decoder.feed(rest);
      for (;;) {
        const nt::StreamDecoder::Result r = decoder.next();
        if (r.status != nt::StreamDecoder::Status::Message) break;
        const auto& m = r.message;
        if (m.header.message_type() == nt::MessageType::Configuration) {
          msg.assign(nt::configuration_message_size(0), 0);
          nt::Configuration c = m.configuration;
          c.protobuf = {};
          msg.resize(nt::encode_configuration(msg, c));
        } else if (m.header.message_type() == nt::MessageType::FftData) {
          const FftEdit e = edit(index++, m.fft);
          offset = static_cast<std::uint16_t>(offset + e.sweep_offset);
          if (e.drop) continue;
          nt::FftData f = m.fft;
          f.fft_data_offset = nt::kFftHeaderSize;
          f.sweep_counter = static_cast<std::uint16_t>(f.sweep_counter + offset);
          if (e.wide) {
            wide.assign(2 * m.fft.bins.size(), 0x5A);  // low bytes: noise the reader must drop
            for (std::size_t b = 0; b < m.fft.bins.size(); ++b) wide[2 * b + 1] = m.fft.bins[b];
            f.depth = nt::BinDepth::Bits16;
            f.bins = wide;
          }
          msg.assign(nt::fft_message_size(f.bin_count(), f.depth), 0);
          msg.resize(nt::encode_fft_data(msg, f));
          ++written;
        } else {
          continue;  // keep-alives and the rest carry nothing the assembler uses
        }
        writer.append(chunk.receive_ns, msg);
      }
    }
  }
  return written;
}

}  // namespace cfear::test
