#pragma once
// A RadarSource over a capture file of any supported format (native, pcap/pcapng, .colraw,
// detected from the first bytes). The recovered byte stream goes through the firmware_if
// StreamDecoder exactly as live TCP data would, and azimuth packets are assembled into
// rotations by cfear::assembly::ScanAssembler, the daemon's own assembler, so a capture gives
// the scans (and poses) cfeard gives for the same bytes: missing azimuths are left out (not
// zero-filled), a scan missing more than max_missing_share is dropped, a sweep-counter
// restart flags the next scan `restart`. 16-bit FFT data is reduced to its top 8 bits, as in
// cfeard. The sensor geometry comes from the capture's configuration
// message (the bin size from its ConfigurationData protobuf when present, as in cfeard); a capture that starts after it (a pcap begun mid-stream) uses `fallback_sensor`
// with the bin count taken from the first FFT packet that has bins, and says so in notes().
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cfear/capture/byte_stream.hpp"
#include "cfear/assembly/scan_assembler.hpp"
#include "cfear/datasets/radar_source.hpp"

namespace cfear::navtech {
class StreamDecoder;
struct Configuration;
struct ConfigurationReading;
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
  double max_missing_share = 0.05;  // a scan missing more azimuths is dropped (cfeard's assembly.max_missing_share)
  std::size_t max_bins = 8192;      // decoder bin capacity
  // A configuration announcing more azimuths per rotation is refused (SourceError): the
  // rotation buffers are sized from it (a real Navtech radar has 400; cfeard's own limit is
  // its capacity.max_azimuths).
  std::uint32_t max_azimuths = 4096;
  datasets::SensorInfo fallback_sensor{};  // when the capture has no configuration message
};

struct RotationStats {
  std::uint64_t scans = 0;               // rotations handed out
  std::uint64_t dropped_incomplete = 0;  // rotations missing more than max_missing_share (or cut by a restart)
  std::uint64_t missing_azimuths = 0;    // azimuths absent from the scans handed out
  std::uint64_t duplicates = 0, late = 0, out_of_order = 0, sweep_resets = 0;
};

struct CaptureStats {
  std::uint64_t chunks = 0;
  std::uint64_t discontinuities = 0;
  std::uint64_t configurations = 0;
  std::uint64_t fft_packets = 0;
  std::uint64_t other_messages = 0;   // keep-alives, unknown ids, …
  std::uint64_t rejected = 0;         // messages the decoder rejected
  std::uint64_t bytes_skipped = 0;    // garbage skipped while resynchronising
  std::uint64_t fft_16bit = 0;        // 16-bit FFT packets (reduced to their top 8 bits)
  std::uint64_t fft_oversized = 0;    // FFT packets with more bins than configured (dropped, as cfeard does)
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
  // True when the capture had no configuration message before its first FFT packet and the
  // geometry is `fallback_sensor`'s (cfeard's file source refuses such a capture).
  bool assumed_configuration() const noexcept { return assumed_; }
  CaptureStats stats() const;
  // Things a user should know about the replay: a truncated file, an assumed configuration,
  // a configuration change. Grows while reading.
  const std::vector<std::string>& notes() const noexcept { return notes_; }
  // What the capture's ConfigurationData protobuf says about the radar, and where the bin size
  // came from ("radar: model …; bin size … m from the protobuf rangeresolutionmetres"), once per
  // change; empty for captures without the protobuf. Information, not problems (those are notes()).
  const std::vector<std::string>& radar_info() const noexcept { return radar_info_; }

 private:
  enum class Event { None, Configured, ScanReady, End };
  Event pump();
  void apply_configuration(const datasets::SensorInfo& sensor);
  void note_configuration(const navtech::Configuration& c, const navtech::ConfigurationReading& reading);
  void collect(std::size_t finished);  // copies the Ready scans of the assembler's last call
  void take(const assembly::AssembledScan& scan, datasets::OwnedScan& out) const;

  std::string path_;
  CaptureOptions options_;
  CaptureFormat format_;
  std::unique_ptr<ByteStream> stream_;
  std::unique_ptr<navtech::StreamDecoder> decoder_;
  std::optional<assembly::ScanAssembler> assembler_;  // sized on the first configuration
  assembly::AssemblerStats carried_;                  // of assemblers replaced by a bigger one
  std::deque<datasets::OwnedScan> ready_;             // assembled, not handed out yet
  std::vector<datasets::OwnedScan> spare_;            // buffers to reuse (no allocation per scan)
  datasets::SensorInfo sensor_;
  bool configured_ = false;
  bool assumed_ = false;
  bool ended_ = false;
  std::int64_t chunk_stamp_ns_ = 0;
  std::span<const std::uint8_t> pending_;  // bytes of the current chunk not yet fed
  std::vector<std::uint8_t> row8_;         // 16-bit bins scaled to 8 bits
  std::vector<std::string> notes_;
  std::vector<std::string> radar_info_;
  std::string last_configuration_note_;  // identity + bin size source, noted when it changes
  CaptureStats stats_;
};

}  // namespace cfear::capture
