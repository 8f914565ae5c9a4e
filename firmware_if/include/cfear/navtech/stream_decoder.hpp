#pragma once
// Streaming Colossus decoder: fed bytes exactly as TCP delivers them (1 byte to many messages
// per chunk), yields complete messages. One buffer, sized at construction; no allocation,
// no exceptions afterwards.
//
//   StreamDecoder dec(StreamDecoder::Limits::client());
//   // either copy in:            or receive straight into the buffer:
//   auto rest = bytes;            auto area = dec.write_area();
//   while (!rest.empty()) {       ssize_t n = recv(fd, area.data(), area.size(), 0);
//     rest = rest.subspan(        dec.commit(static_cast<std::size_t>(n));
//         dec.feed(rest));
//     while (true) { auto r = dec.next(); if (r.status == StreamDecoder::Status::NeedMore) break; … }
//   }
//
// Views in a returned Result (payload, configuration.protobuf, fft.bins) point into the
// decoder's buffer and stay valid until the next call of next(), feed(), write_area() or commit().
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cfear/navtech/messages.hpp"
#include "cfear/navtech/protocol.hpp"

namespace cfear::navtech {

class StreamDecoder {
 public:
  struct Limits {
    std::size_t max_payload_bytes = 65536;  // larger lengths are rejected (then resync)
    std::size_t max_bins = 8192;            // FFT bin capacity (e.g. the ring slot size)
    std::uint8_t min_version = 1;           // accepted header versions [min, max]
    std::uint8_t max_version = 1;
    std::size_t read_slack = 16384;         // extra buffer room so recv() chunks can be large

    // A client (talks to a radar): versions 1..1.
    static Limits client() noexcept { return Limits{}; }
    // A server (fake radar, reads commands from clients): versions 0..1, small payloads.
    static Limits server() noexcept {
      Limits l;
      l.min_version = 0;
      l.max_payload_bytes = 4096;
      l.read_slack = 4096;
      return l;
    }
  };

  enum class Status : std::uint8_t {
    NeedMore,  // no complete message buffered: feed more bytes
    Message,   // Result::message is valid
    Rejected,  // a message was dropped; Result::error says why (and header if known)
  };

  struct Message {
    Header header;
    std::span<const std::uint8_t> payload;  // the whole payload
    // Filled according to header.type; the other stays default.
    Configuration configuration;  // type 10
    FftData fft;                  // type 30 / 31
    bool known_type = true;       // false for ids not in MessageType (skipped by length)
  };

  struct Result {
    Status status = Status::NeedMore;
    DecodeError error = DecodeError::None;
    Message message;  // header set for Message and Rejected; payload view set unless PayloadTooLarge
  };

  struct Stats {
    std::uint64_t bytes_in = 0;         // bytes fed or committed
    std::uint64_t messages = 0;         // messages returned (known and unknown)
    std::uint64_t unknown_types = 0;    // of those, with ids not in MessageType
    std::uint64_t bytes_skipped = 0;    // bytes dropped while looking for a signature
    std::uint64_t resyncs = 0;          // times the stream lost the signature
    std::uint64_t rejected = 0;         // messages rejected (sum of errors[])
    std::array<std::uint64_t, kDecodeErrorCount> errors{};  // indexed by DecodeError

    std::uint64_t count(DecodeError e) const noexcept {
      return errors[static_cast<std::size_t>(e)];
    }
  };

  // Allocates the one buffer: kHeaderSize + max_payload_bytes + read_slack bytes
  // (max_payload_bytes is capped at 2^32 - 1, read_slack kept within [1, 2^30]).
  explicit StreamDecoder(Limits limits = Limits::client());

  // Copies as much of `bytes` as fits and returns the rest (empty when all was taken).
  // If nothing fits, call next() until NeedMore first.
  std::span<const std::uint8_t> feed(std::span<const std::uint8_t> bytes) noexcept;

  // Free room at the end of the buffer (compacting first); never empty after next() returned
  // NeedMore. Receive into it, then commit() the number of bytes written.
  std::span<std::uint8_t> write_area() noexcept;
  void commit(std::size_t bytes) noexcept;  // bytes <= write_area().size()

  // The next complete message, or a rejection, or NeedMore.
  Result next() noexcept;

  // Forget buffered bytes (e.g. after a reconnect). Stats are kept.
  void reset() noexcept;

  std::size_t buffered() const noexcept { return end_ - begin_; }
  const Limits& limits() const noexcept { return limits_; }
  const Stats& stats() const noexcept { return stats_; }

 private:
  void compact() noexcept;
  bool find_signature() noexcept;  // drops bytes before a (possible) signature start
  Result reject(DecodeError error, const Header& header) noexcept;

  Limits limits_;
  std::vector<std::uint8_t> buffer_;  // sized once in the constructor
  std::size_t begin_ = 0;             // first unconsumed byte
  std::size_t end_ = 0;               // one past the last buffered byte
  std::size_t release_ = 0;           // bytes of the message returned last, dropped on next()
  bool in_sync_ = true;               // false while skipping garbage (counts one resync)
  Stats stats_;
};

}  // namespace cfear::navtech
