#include "cfear/sim/scan_stats.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace cfear::sim {

namespace {
double quantile(const std::array<std::uint64_t, 256>& hist, double q) {
  std::uint64_t total = 0;
  for (auto c : hist) total += c;
  if (total == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(q * static_cast<double>(total - 1));
  std::uint64_t seen = 0;
  for (std::size_t v = 0; v < hist.size(); ++v) {
    seen += hist[v];
    if (seen > target) return static_cast<double>(v);
  }
  return 255.0;
}

// Width (in bins) of the peak at j, measured 20 units below it; 0 when it is not an isolated
// peak (higher bins within 12 bins, or the drop is not reached within 20 bins).
double peak_width(const std::uint8_t* row, std::uint32_t bins, std::uint32_t j) {
  const int peak = row[j];
  const int level = peak - 20;
  const std::uint32_t lo = j >= 12 ? j - 12 : 0;
  const std::uint32_t hi = std::min(bins - 1, j + 12);
  for (std::uint32_t k = lo; k <= hi; ++k) {
    if (row[k] > peak || (row[k] == peak && k < j)) return 0.0;
  }
  int left = -1;
  int right = -1;
  for (int d = 1; d <= 20; ++d) {
    if (left < 0 && static_cast<int>(j) - d >= 0 && row[j - static_cast<std::uint32_t>(d)] <= level) left = d;
    if (right < 0 && j + static_cast<std::uint32_t>(d) < bins && row[j + static_cast<std::uint32_t>(d)] <= level) right = d;
  }
  if (left < 0 || right < 0) return 0.0;
  return static_cast<double>(left + right);
}
}  // namespace

void StatsAccumulator::add(const std::uint8_t* data, std::uint32_t azimuths, std::uint32_t bins, std::size_t stride) {
  const std::uint32_t far_start = static_cast<std::uint32_t>(0.744 * bins);
  for (std::uint32_t i = 0; i < azimuths; ++i) {
    const std::uint8_t* row = data + i * stride;
    for (std::uint32_t j = 0; j < bins; ++j) {
      ++hist_[row[j]];
      if (j >= far_start) ++far_hist_[row[j]];
      const std::size_t band = std::min<std::size_t>(13, static_cast<std::size_t>(j) * 14 / bins);
      band_sum_[band] += row[j];
      band_ge40_[band] += row[j] >= 40 ? 1U : 0U;
      ++band_n_[band];
    }
    for (std::size_t j = 0; j < near_sum_.size() && j < bins; ++j) near_sum_[j] += row[j];
    for (std::uint32_t j = 20; j + 20 < bins; ++j) {
      if (row[j] < 90) continue;
      const double w = peak_width(row, bins, j);
      if (w > 0.0) {
        width_sum_ += w;
        ++peaks_;
      }
    }
    ++rows_;
  }
}

IntensityStats StatsAccumulator::result() const {
  IntensityStats s;
  double sum = 0.0;
  std::uint64_t ge40 = 0;
  std::uint64_t ge60 = 0;
  std::uint64_t ge80 = 0;
  for (std::size_t v = 0; v < hist_.size(); ++v) {
    s.samples += hist_[v];
    sum += static_cast<double>(v) * static_cast<double>(hist_[v]);
    if (v >= 40) ge40 += hist_[v];
    if (v >= 60) ge60 += hist_[v];
    if (v >= 80) ge80 += hist_[v];
    if (hist_[v] > 0) s.max = static_cast<double>(v);
  }
  if (s.samples == 0) return s;
  const auto n = static_cast<double>(s.samples);
  s.mean = sum / n;
  s.median = quantile(hist_, 0.5);
  s.p90 = quantile(hist_, 0.9);
  s.p95 = quantile(hist_, 0.95);
  s.p99 = quantile(hist_, 0.99);
  s.frac_ge40 = static_cast<double>(ge40) / n;
  s.frac_ge60 = static_cast<double>(ge60) / n;
  s.frac_ge80 = static_cast<double>(ge80) / n;
  s.strong_per_azimuth = static_cast<double>(ge60) / static_cast<double>(rows_);
  s.far_median = quantile(far_hist_, 0.5);
  for (std::size_t j = 0; j < near_sum_.size(); ++j) s.near_profile[j] = near_sum_[j] / static_cast<double>(rows_);
  s.peaks = peaks_;
  for (std::size_t b = 0; b < band_sum_.size(); ++b) {
    if (band_n_[b] == 0) continue;
    s.band_mean[b] = band_sum_[b] / static_cast<double>(band_n_[b]);
    s.band_ge40[b] = static_cast<double>(band_ge40_[b]) / static_cast<double>(band_n_[b]);
  }
  s.peak_width_bins = peaks_ > 0 ? width_sum_ / peaks_ : 0.0;
  return s;
}

IntensityStats compute_stats(const PolarBlock& block) {
  StatsAccumulator acc;
  acc.add(block);
  return acc.result();
}

namespace {
// Parses the comma-separated integers of `line` from field `skip` on into `out`.
void parse_row(const std::string& line, std::size_t skip, std::vector<std::uint8_t>& out,
               const std::filesystem::path& file, std::size_t line_no) {
  std::size_t field = 0;
  const char* p = line.data();
  const char* end = line.data() + line.size();
  while (p < end) {
    const char* comma = std::find(p, end, ',');
    if (field >= skip) {
      int v = 0;
      const auto [ptr, ec] = std::from_chars(p, comma, v);
      if (ec != std::errc() || v < 0 || v > 255) {
        throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": field " +
                                 std::to_string(field + 1) + " is not an intensity 0-255");
      }
      out.push_back(static_cast<std::uint8_t>(v));
      (void)ptr;
    }
    ++field;
    p = comma == end ? end : comma + 1;
  }
}
}  // namespace

PolarBlock read_mulran_ray_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  PolarBlock b;
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::uint8_t> row;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    row.clear();
    parse_row(line, 4, row, file, line_no);
    if (b.azimuths == 0) b.bins = static_cast<std::uint32_t>(row.size());
    if (row.size() != b.bins || row.empty()) {
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(b.bins) + " bins, found " + std::to_string(row.size()));
    }
    b.data.insert(b.data.end(), row.begin(), row.end());
    ++b.azimuths;
  }
  if (b.azimuths == 0) throw std::runtime_error(file.string() + ": no azimuths");
  return b;
}

PolarBlock read_single_azimuth_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  std::string line;
  std::getline(in, line);
  PolarBlock b;
  parse_row(line, 0, b.data, file, 1);
  if (b.data.empty()) throw std::runtime_error(file.string() + ": no bins");
  b.azimuths = 1;
  b.bins = static_cast<std::uint32_t>(b.data.size());
  return b;
}

std::string format_stats(const IntensityStats& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "mean %.2f median %.0f p90 %.0f p95 %.0f p99 %.0f max %.0f | >=40 %.2f%% >=60 %.2f%% >=80 %.2f%% | "
                ">=60 per azimuth %.1f | far median %.0f | near %.0f %.0f %.0f %.0f %.0f %.0f %.0f %.0f %.0f %.0f | "
                "peak width %.1f bins (%u peaks)",
                s.mean, s.median, s.p90, s.p95, s.p99, s.max, 100 * s.frac_ge40, 100 * s.frac_ge60, 100 * s.frac_ge80,
                s.strong_per_azimuth, s.far_median, s.near_profile[0], s.near_profile[1], s.near_profile[2],
                s.near_profile[3], s.near_profile[4], s.near_profile[5], s.near_profile[6], s.near_profile[7],
                s.near_profile[8], s.near_profile[9], s.peak_width_bins, s.peaks);
  return buf;
}

std::string format_comparison(const IntensityStats& r, const IntensityStats& s, const std::string& real_name,
                              const std::string& sim_name) {
  std::string out = "| statistic | " + real_name + " | " + sim_name + " |\n|---|---|---|\n";
  char buf[160];
  const auto row = [&](const char* name, double a, double b, int digits) {
    char fa[32];
    char fb[32];
    std::snprintf(fa, sizeof fa, "%.*f", digits, a);
    std::snprintf(fb, sizeof fb, "%.*f", digits, b);
    std::snprintf(buf, sizeof buf, "| %s | %s | %s |\n", name, fa, fb);
    out += buf;
  };
  row("mean", r.mean, s.mean, 1);
  row("median", r.median, s.median, 0);
  row("90th percentile", r.p90, s.p90, 0);
  row("95th percentile", r.p95, s.p95, 0);
  row("99th percentile", r.p99, s.p99, 0);
  row("max", r.max, s.max, 0);
  row("bins >= 40 (%)", 100 * r.frac_ge40, 100 * s.frac_ge40, 2);
  row("bins >= 60 (%)", 100 * r.frac_ge60, 100 * s.frac_ge60, 2);
  row("bins >= 80 (%)", 100 * r.frac_ge80, 100 * s.frac_ge80, 2);
  row("bins >= 60 per azimuth", r.strong_per_azimuth, s.strong_per_azimuth, 1);
  row("far-range median", r.far_median, s.far_median, 0);
  for (int j : {0, 4, 5, 6, 7, 8, 10}) {
    char name[32];
    std::snprintf(name, sizeof name, "mean of bin %d", j);
    row(name, r.near_profile[static_cast<std::size_t>(j)], s.near_profile[static_cast<std::size_t>(j)], 1);
  }
  row("peak width at -20 (bins)", r.peak_width_bins, s.peak_width_bins, 1);
  for (std::size_t b = 0; b < r.band_mean.size(); ++b) {
    char name[64];
    std::snprintf(name, sizeof name, "band %zu/14: mean", b + 1);
    row(name, r.band_mean[b], s.band_mean[b], 1);
    std::snprintf(name, sizeof name, "band %zu/14: bins >= 40 (%%)", b + 1);
    row(name, 100 * r.band_ge40[b], 100 * s.band_ge40[b], 2);
  }
  return out;
}

}  // namespace cfear::sim
