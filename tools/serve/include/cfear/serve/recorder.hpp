#pragma once
// `cfear record`: connects to a radar (or `cfear serve`), asks for FFT data once the
// configuration has arrived, and writes every received byte, with its receive time, to a
// native capture. Records reach the kernel as they arrive (NativeWriter), so stopping the
// recorder with SIGTERM/SIGINT at any moment leaves a complete, replayable file.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace cfear::serve {

struct RecordOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 6317;
  std::filesystem::path output;
  double connect_timeout_s = 5.0;
  double duration_s = 0.0;        // 0 = until stopped or the radar closes
  std::uint64_t max_packets = 0;  // stop after this many FFT packets; 0 = no limit
  std::function<void(const std::string&)> log;  // default: stderr
};

struct RecordStats {
  std::uint64_t records = 0;
  std::uint64_t bytes = 0;
  std::uint64_t fft_packets = 0;
  std::uint64_t configurations = 0;
  bool radar_closed = false;  // the other side ended the connection
};

// Records until `stop`, the duration, the packet limit, or the radar closing the connection.
// Throws std::runtime_error when it cannot connect or write.
RecordStats record(const RecordOptions& options, const std::atomic<bool>& stop);

}  // namespace cfear::serve
