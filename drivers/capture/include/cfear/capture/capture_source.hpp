#pragma once
// A RadarSource over a capture file of any supported format (native, pcap/pcapng, .colraw,
// detected from the first bytes). The recovered byte stream goes through the firmware_if
// StreamDecoder exactly as live TCP data would, and azimuth packets are assembled into
// rotations by RotationAssembler. The sensor geometry comes from the capture's configuration
// message; a capture that starts after it (a pcap begun mid-stream) uses `fallback_sensor`
// with the bin count taken from the first FFT packet, and says so in notes().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cfear/capture/byte_stream.hpp"
#include "cfear/capture/rotation_assembler.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::navtech {
class StreamDecoder;
}

namespace cfear::capture {

enum class CaptureFormat { Native, Pcap, Colraw };
const char* to_string(CaptureFormat format) noexcept;

// Detects the format from the file's first bytes; throws datasets::SourceError for an empty
// or unrecognised file.
CaptureFormat detect_format(const std::filesystem::path& path);
// Opens the byte stream of any capture format.
std::unique_ptr<ByteStream> open_byte_stream(const std::filesystem::path& path, std::uint16_t radar_port = 6317);

struct CaptureOptions {
  std::uint16_t radar_port = 6317;  // pcap: TCP port of the radar
  double min_fill = 0.95;           // share of azimuths a rotation needs (cfeard: max_missing_share 0.05)
  std::size_t max_bins = 8192;      // decoder bin capacity
  datasets::SensorInfo fallback_sensor{};  // when the capture has no configuration message
};

struct CaptureStats {
  std::uint64_t chunks = 0;
  std::uint64_t discontinuities = 0;
  std::uint64_t configurations = 0;
  std::uint64_t fft_packets = 0;
  std::uint64_t other_messages = 0;   // keep-alives, unknown ids, …
  std::uint64_t rejected = 0;         // messages the decoder rejected
  std::uint64_t bytes_skipped = 0;    // garbage skipped while resynchronising
  RotationStats rotations;
};

class CaptureSource final : public datasets::RadarSource {
 public:
  // Opens the file and reads ahead to the sensor configuration. Throws datasets::SourceError.
  explicit CaptureSource(const std::filesystem::path& path, CaptureOptions options = {});
  ~CaptureSource() override;

  const datasets::SensorInfo& sensor() const noexcept override { return sensor_; }
  bool next(datasets::OwnedScan& out) override;

  CaptureFormat format() const noexcept { return format_; }
  CaptureStats stats() const;
  // Things a user should know about the replay: a truncated file, an assumed configuration,
  // a configuration change. Grows while reading.
  const std::vector<std::string>& notes() const noexcept { return notes_; }

 private:
  enum class Event { None, Configured, ScanReady, End };
  Event pump();
  void apply_configuration(const datasets::SensorInfo& sensor);

  std::string path_;
  CaptureOptions options_;
  CaptureFormat format_;
  std::unique_ptr<ByteStream> stream_;
  std::unique_ptr<navtech::StreamDecoder> decoder_;
  RotationAssembler assembler_;
  datasets::SensorInfo sensor_;
  bool configured_ = false;
  bool ended_ = false;
  bool scan_ready_ = false;
  std::int64_t chunk_stamp_ns_ = 0;
  std::span<const std::uint8_t> pending_;  // bytes of the current chunk not yet fed
  std::vector<std::uint8_t> row8_;         // 16-bit bins scaled to 8 bits
  std::vector<std::string> notes_;
  CaptureStats stats_;
};

}  // namespace cfear::capture
