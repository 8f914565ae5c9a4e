#pragma once
// Synthetic radar rotations for daemon tests: a 2-D world of point reflectors and walls seen
// by a sensor driving a gentle curve. Polar 8-bit bins with background noise. Deterministic.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cfear::test {

struct SyntheticScan {
  std::uint32_t azimuths = 0, bins = 0;
  std::vector<std::uint8_t> data;         // azimuths * bins
  std::vector<std::uint16_t> ticks;       // encoder ticks per azimuth
  std::vector<std::int64_t> stamp_ns;     // per azimuth
};

struct SyntheticWorld {
  std::uint32_t azimuths = 400, bins = 500, encoder = 5600;
  double resolution_m = 0.2;
  std::int64_t t0_ns = 1'700'000'000'000'000'000LL;
  std::int64_t period_ns = 250'000'000;  // 4 Hz
  double speed_mps = 4.0, yaw_rate_radps = 0.1;
  std::vector<std::pair<double, double>> landmarks;

  SyntheticWorld() {
    std::uint64_t s = 12345;
    auto rnd = [&s] {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (int i = 0; i < 500; ++i) landmarks.emplace_back(-80 + 160 * rnd(), -80 + 160 * rnd());
    for (double t = -60; t <= 60; t += 0.4) {  // walls: a corridor and a cross street
      landmarks.emplace_back(t, 15.0);
      landmarks.emplace_back(t, -18.0);
      landmarks.emplace_back(35.0, t);
    }
  }

  SyntheticScan scan(std::uint32_t k) const {
    SyntheticScan out;
    out.azimuths = azimuths;
    out.bins = bins;
    out.data.assign(static_cast<std::size_t>(azimuths) * bins, 0);
    std::uint64_t s = 777 + k;
    for (auto& b : out.data) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      b = static_cast<std::uint8_t>((s >> 59) + 10);  // noise 10..41
    }
    const double t = static_cast<double>(k) * static_cast<double>(period_ns) * 1e-9;
    const double yaw = yaw_rate_radps * t;
    // Pose along a circular arc.
    const double radius = speed_mps / yaw_rate_radps;
    const double px = radius * std::sin(yaw), py = radius * (1 - std::cos(yaw));
    const double two_pi = 2 * std::numbers::pi;
    for (const auto& [lx, ly] : landmarks) {
      const double dx = lx - px, dy = ly - py;
      const double xs = std::cos(yaw) * dx + std::sin(yaw) * dy;
      const double ys = -std::sin(yaw) * dx + std::cos(yaw) * dy;
      const double r = std::hypot(xs, ys);
      const auto bin = static_cast<std::int64_t>(r / resolution_m);
      if (bin < 2 || bin >= static_cast<std::int64_t>(bins) - 2) continue;
      double bearing = std::atan2(ys, xs);
      if (bearing < 0) bearing += two_pi;
      const auto centre = static_cast<std::int64_t>(std::lround(bearing / two_pi * azimuths));
      for (std::int64_t da = -1; da <= 1; ++da) {
        const auto a = static_cast<std::size_t>((centre + da + azimuths) % azimuths);
        for (std::int64_t db = -1; db <= 1; ++db) {
          const std::uint8_t v = (da == 0 && db == 0) ? 200 : 110;
          auto& cell = out.data[a * bins + static_cast<std::size_t>(bin + db)];
          if (cell < v) cell = v;
        }
      }
    }
    out.ticks.resize(azimuths);
    out.stamp_ns.resize(azimuths);
    for (std::uint32_t i = 0; i < azimuths; ++i) {
      out.ticks[i] = static_cast<std::uint16_t>(i * (encoder / azimuths));
      out.stamp_ns[i] = t0_ns + static_cast<std::int64_t>(k) * period_ns +
                        static_cast<std::int64_t>(i) * (period_ns / azimuths);
    }
    return out;
  }
};

}  // namespace cfear::test
