// libFuzzer target: the capture readers (native .cfcap, pcap/pcapng through libpcap, .colraw)
// behind cfear::capture::CaptureSource, fed the input as a whole capture file. The file is a
// memfd (or, without memfd_create, a file under /dev/shm or the temp directory) rewritten per
// input and opened through its path, as `cfear replay` opens a capture.
// Oracles (capture_source.hpp, radar_source.hpp, scan_assembler.hpp): the constructor and next()
// throw datasets::SourceError or nothing; the constructor returns with the geometry known (a
// configuration message, or an FFT packet and a note saying the configuration was assumed);
// every scan handed out is a compacted rotation: 1..65535 rows (azimuth_samples is 16 bits), 1
// to CaptureOptions::max_bins bins, every per-row vector the same length, every row valid, each
// encoder slot once, angles in [0, 2 pi), the scan stamp between its first and last row's, a
// finite positive bin size; a restart flag only after a sweep-counter reset; no more rows than
// FFT packets kept; the statistics count what was handed out (rotations.scans) and never go
// back; the missing azimuths of the scans handed out stay within max_missing_share; the end is
// final (next() stays false).
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <numbers>
#include <string>

#include "cfear/capture/capture_source.hpp"
#include "cfear/datasets/radar_source.hpp"

using cfear::capture::CaptureOptions;
using cfear::capture::CaptureSource;
using cfear::capture::CaptureStats;
using cfear::datasets::OwnedScan;
using cfear::datasets::SourceError;

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "capture fuzz oracle failed: %s\n", what);
    std::abort();
  }
}

// The bin capacity: the assembler holds two rotations of azimuths x bins, and a configuration
// may announce 65535 azimuths, so 256 bins keep one input within 2 x 16 MiB.
constexpr std::size_t kMaxBins = 256;
constexpr std::uint32_t kMaxAzimuths = 65535;

CaptureOptions options() {
  CaptureOptions o;
  o.max_bins = kMaxBins;
  return o;  // radar port 6317, max_missing_share 0.05, fallback_sensor: 400 azimuths, encoder 5600
}

// The per-process capture file: created once, truncated and rewritten for every input.
struct CaptureFile {
  int fd = -1;
  std::filesystem::path path;
  bool unlink_at_exit = false;

  CaptureFile() {
    fd = ::memfd_create("cfear-capture-fuzz", MFD_CLOEXEC);
    if (fd >= 0) {
      path = "/proc/self/fd/" + std::to_string(fd);
      return;
    }
    const std::filesystem::path dir =
        std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    path = dir / ("cfear-capture-fuzz-" + std::to_string(::getpid()) + ".bin");
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    require(fd >= 0, "cannot create the capture file");
    unlink_at_exit = true;
  }
  ~CaptureFile() {
    if (fd >= 0) ::close(fd);
    if (unlink_at_exit) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  }
  CaptureFile(const CaptureFile&) = delete;
  CaptureFile& operator=(const CaptureFile&) = delete;

  void write(const std::uint8_t* data, std::size_t size) const {
    require(::ftruncate(fd, 0) == 0, "cannot truncate the capture file");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
      require(n > 0, "cannot write the capture file");
      done += static_cast<std::size_t>(n);
    }
  }
};

// Counters that only ever grow.
void require_monotonic(const CaptureStats& before, const CaptureStats& now) {
  require(now.chunks >= before.chunks && now.discontinuities >= before.discontinuities &&
              now.configurations >= before.configurations && now.fft_packets >= before.fft_packets &&
              now.other_messages >= before.other_messages && now.rejected >= before.rejected &&
              now.bytes_skipped >= before.bytes_skipped && now.fft_16bit >= before.fft_16bit &&
              now.fft_oversized >= before.fft_oversized && now.rotations.scans >= before.rotations.scans &&
              now.rotations.dropped_incomplete >= before.rotations.dropped_incomplete &&
              now.rotations.missing_azimuths >= before.rotations.missing_azimuths &&
              now.rotations.duplicates >= before.rotations.duplicates && now.rotations.late >= before.rotations.late &&
              now.rotations.out_of_order >= before.rotations.out_of_order &&
              now.rotations.sweep_resets >= before.rotations.sweep_resets,
          "statistics never decrease");
}

void require_consistent(const CaptureStats& s) {
  require(s.discontinuities <= s.chunks, "discontinuities <= chunks");
  require(s.fft_16bit <= s.fft_packets, "16-bit FFT packets <= FFT packets");
  require(s.fft_oversized <= s.fft_packets, "oversized FFT packets <= FFT packets");
}

void require_sensor(const cfear::datasets::SensorInfo& s) {
  require(s.azimuths >= 1 && s.azimuths <= kMaxAzimuths, "sensor azimuths 1-65535");
  require(s.bins >= 1 && s.bins <= kMaxBins, "sensor bins 1-max_bins");
  require(s.encoder_size >= 1, "sensor encoder size >= 1");
  require(std::isfinite(s.range_resolution_m) && s.range_resolution_m > 0.0, "sensor bin size finite, > 0");
  require(std::isfinite(s.range_offset_m), "sensor range offset finite");
}

std::bitset<65536> g_ticks;

void require_scan(const OwnedScan& s, const CaptureStats& st) {
  const std::size_t rows = s.azimuths;
  require(rows >= 1 && rows <= kMaxAzimuths, "scan azimuths 1-65535");
  require(s.bins >= 1 && s.bins <= kMaxBins, "scan bins 1-max_bins");
  require(s.bins8.size() == rows * s.bins, "bins8 holds azimuths x bins");
  require(s.encoder_ticks.size() == rows && s.azimuth_rad.size() == rows && s.stamp_ns.size() == rows &&
              s.valid.size() == rows,
          "one tick, angle, stamp and valid flag per azimuth");
  for (std::size_t r = 0; r < rows; ++r) {
    require(s.valid[r] == 1, "missing azimuths are left out, every row handed out is valid");
    require(std::isfinite(s.azimuth_rad[r]) && s.azimuth_rad[r] >= 0.0 && s.azimuth_rad[r] < 2.0 * std::numbers::pi,
            "azimuth angle in [0, 2 pi)");
    require(!g_ticks.test(s.encoder_ticks[r]), "each encoder position once per scan");
    g_ticks.set(s.encoder_ticks[r]);
  }
  for (std::size_t r = 0; r < rows; ++r) g_ticks.reset(s.encoder_ticks[r]);
  const std::int64_t first = s.stamp_ns.front(), last = s.stamp_ns.back();
  require(s.scan_stamp_ns >= std::min(first, last) && s.scan_stamp_ns <= std::max(first, last),
          "scan stamp between its first and last azimuth's");
  require(std::isfinite(s.range_resolution_m) && s.range_resolution_m > 0.0, "scan bin size finite, > 0");
  require(std::isfinite(s.range_offset_m), "scan range offset finite");
  require(!s.restart || st.rotations.sweep_resets >= 1, "a restart flag follows a sweep-counter reset");
}

void run(const std::filesystem::path& path) {
  const CaptureOptions opt = options();
  CaptureSource src(path, opt);
  CaptureStats prev = src.stats();
  require_consistent(prev);
  require_sensor(src.sensor());
  require(prev.configurations >= 1 || src.assumed_configuration(), "constructed with the geometry known");
  if (src.assumed_configuration())
    require(prev.fft_packets >= 1 && !src.notes().empty(), "an assumed configuration comes from an FFT packet, noted");

  OwnedScan scan;
  std::uint64_t scans = 0, rows = 0;
  while (src.next(scan)) {
    const CaptureStats st = src.stats();
    require_monotonic(prev, st);
    require_consistent(st);
    require_sensor(src.sensor());
    ++scans;
    rows += scan.azimuths;
    require(st.rotations.scans >= scans, "rotations.scans counts every scan handed out");
    require(rows <= st.fft_packets - st.fft_oversized, "no more rows than FFT packets kept");
    require_scan(scan, st);
    prev = st;
  }
  const CaptureStats end = src.stats();
  require_monotonic(prev, end);
  require_consistent(end);
  require(end.rotations.scans == scans, "rotations.scans equals the scans handed out");
  // A scan handed out misses at most max_missing_share of its expected azimuths (rows + missing).
  const double share = opt.max_missing_share;
  const auto missing = static_cast<double>(end.rotations.missing_azimuths);
  require(missing <= share * (static_cast<double>(rows) + missing) * (1.0 + 1e-9) + 1e-6,
          "missing azimuths of the scans handed out within max_missing_share");
  require(!src.next(scan) && src.stats().rotations.scans == scans, "the end of the capture is final");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CaptureFile file;
  file.write(data, size);
  try {
    run(file.path);
  } catch (const SourceError&) {
    // The documented failure: a malformed, truncated-before-data or unrecognised capture.
  } catch (const std::exception& e) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "capture fuzz: unexpected exception: %s\n", e.what());
    require(false, "CaptureSource threw something other than datasets::SourceError");
  } catch (...) {
    require(false, "CaptureSource threw something other than datasets::SourceError");
  }
  return 0;
}
