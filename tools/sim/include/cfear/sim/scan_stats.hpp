#pragma once
// Intensity statistics of polar scans, used to calibrate the simulator against real Navtech
// data (docs/simulator.md) and by the calibration test.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cfear::sim {

// A block of 8-bit polar data, rows = azimuths.
struct PolarBlock {
  std::uint32_t azimuths = 0;
  std::uint32_t bins = 0;
  std::vector<std::uint8_t> data;  // azimuths * bins
};

struct IntensityStats {
  std::uint64_t samples = 0;
  double mean = 0.0;
  double median = 0.0;
  double p90 = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  double frac_ge40 = 0.0;
  double frac_ge60 = 0.0;
  double frac_ge80 = 0.0;
  double strong_per_azimuth = 0.0;       // bins >= 60 per azimuth
  double far_median = 0.0;               // median of the last 26 % of bins (2500-3359 on a CIR204)
  std::array<double, 12> near_profile{}; // mean of bins 0..11 over azimuths
  double peak_width_bins = 0.0;          // mean width at 20 units below isolated peaks >= 90
  std::uint32_t peaks = 0;               // peaks the width was measured on
  // Range profile: 14 equal bands of bins (240 bins each on a CIR204).
  std::array<double, 14> band_mean{};
  std::array<double, 14> band_ge40{};     // fraction of the band's bins >= 40
};

// Accumulates over any number of blocks (e.g. several simulated scans).
class StatsAccumulator {
 public:
  void add(const std::uint8_t* data, std::uint32_t azimuths, std::uint32_t bins, std::size_t stride);
  void add(const PolarBlock& block) { add(block.data.data(), block.azimuths, block.bins, block.bins); }
  IntensityStats result() const;

 private:
  std::array<std::uint64_t, 256> hist_{};
  std::array<std::uint64_t, 256> far_hist_{};
  std::array<double, 12> near_sum_{};
  std::array<double, 14> band_sum_{};
  std::array<std::uint64_t, 14> band_ge40_{};
  std::array<std::uint64_t, 14> band_n_{};
  std::uint64_t rows_ = 0;
  double width_sum_ = 0.0;
  std::uint32_t peaks_ = 0;
};

IntensityStats compute_stats(const PolarBlock& block);

// MulRan raw "ray" CSV: per line ns, angle_deg, encoder tick, sweep counter, bins...
// Throws std::runtime_error with the file name and line on malformed input.
PolarBlock read_mulran_ray_csv(const std::filesystem::path& file);
// A single comma-separated row of bins (navtech-one-azimuth-fft.csv).
PolarBlock read_single_azimuth_csv(const std::filesystem::path& file);

// "name  real  sim" table lines for docs and the CLI.
std::string format_comparison(const IntensityStats& real, const IntensityStats& sim, const std::string& real_name,
                              const std::string& sim_name);
std::string format_stats(const IntensityStats& s);

}  // namespace cfear::sim
