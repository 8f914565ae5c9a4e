#include "cfear/eval/plots.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdarg>
#include <fstream>
#include <cstdio>
#include <limits>

#include "cfear/eval/plot_axes.hpp"
#include "cfear/eval/svg.hpp"

namespace cfear::eval {
namespace {

using Anchor = SvgDocument::Anchor;
constexpr std::array<const char*, 8> kColours = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e",
                                                 "#9467bd", "#8c564b", "#e377c2", "#17becf"};

__attribute__((format(printf, 1, 2))) std::string printf_string(const char* fmt, ...) {
  char buffer[160];
  std::va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof(buffer), fmt, args);
  va_end(args);
  return buffer;
}

Interval bounds(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, bool use_x) {
  Interval r{std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  for (const auto* points : {&a, &b})
    for (const auto& p : *points) {
      const double v = use_x ? p.x() : p.y();
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  const double margin = std::max(r.span() * 0.05, 1.0);
  return {r.lo - margin, r.hi + margin};
}

struct LegendEntry {
  std::string label;
  std::string colour;
  bool marker = false;  // a dot instead of a line
};

void legend(SvgDocument& svg, double x, double y, const std::vector<LegendEntry>& entries) {
  std::size_t longest = 0;
  for (const auto& e : entries) longest = std::max(longest, e.label.size());
  const double width = 50.0 + 7.0 * static_cast<double>(longest);
  svg.rect(x - 8, y - 14, width, 20.0 * static_cast<double>(entries.size()) + 6, "white", "#999");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double row = y + 20.0 * static_cast<double>(i);
    if (entries[i].marker)
      svg.circle(x + 13, row - 4, 5, entries[i].colour, "#222");
    else
      svg.line(x, row - 4, x + 26, row - 4, entries[i].colour, 3.0);
    svg.text(x + 34, row, entries[i].label, 12);
  }
}

}  // namespace

std::string trajectory_svg(const SequenceResult& s) {
  std::vector<Eigen::Vector2d> gt;
  std::vector<Eigen::Vector2d> est;
  const auto& g = s.pairs.gt.poses;
  const auto& e = s.pairs.est.poses;
  if (!g.empty()) {
    const Eigen::Isometry3d anchor = g.front() * e.front().inverse();
    for (std::size_t i = 0; i < g.size(); ++i) {
      gt.push_back(g[i].translation().head<2>());
      est.push_back((anchor * e[i]).translation().head<2>());
    }
  }
  SvgDocument svg(820, 760);
  PlotPanel panel(90, 60, 700, 620, bounds(gt, est, true), bounds(gt, est, false));
  panel.make_equal_aspect();
  panel.draw_frame(svg, "x [m]", "y [m]");
  std::vector<Eigen::Vector2d> gt_px, est_px;
  for (const auto& p : gt) gt_px.push_back(panel.map(p));
  for (const auto& p : est) est_px.push_back(panel.map(p));
  svg.polyline(gt_px, "#222222", 2.0);
  svg.polyline(est_px, kColours[0], 2.0);
  if (!gt_px.empty()) svg.circle(gt_px.front().x(), gt_px.front().y(), 6, "#2ca02c", "#222");
  std::string title = "Trajectory " + s.name;
  svg.text(90, 28, title, 17, Anchor::Start, "#222", 0.0, true);
  std::string subtitle = printf_string("%.0f m, ATE (SE(2)-aligned) %.2f m", s.length_m, s.ate.rmse_m);
  if (s.has_segments())
    subtitle += printf_string(", KITTI %.2f %% / %.2f deg/100m", s.kitti.translation_pct, s.kitti.rotation_deg_per_100m);
  svg.text(90, 48, subtitle, 13, Anchor::Start, "#444");
  legend(svg, panel.left() + 14, panel.top() + 22,
         {{"ground truth", "#222222"}, {"estimate (aligned at start)", kColours[0]}, {"start", "#2ca02c", true}});
  return svg.str();
}

std::string segment_error_svg(const EvalReport& report) {
  struct Series {
    std::string name, colour;
    std::vector<LengthSummary> points;
    double width;
  };
  std::vector<Series> series;
  for (std::size_t i = 0; i < report.sequences.size(); ++i) {
    const auto& s = report.sequences[i];
    if (s.has_segments())
      series.push_back({s.name, kColours[i % kColours.size()], summarize_by_length(s.segments), 2.0});
  }
  if (series.empty()) return {};
  if (series.size() > 1) {
    std::vector<SegmentError> all;
    for (const auto& s : report.sequences) all.insert(all.end(), s.segments.begin(), s.segments.end());
    series.push_back({"all (pooled)", "#222222", summarize_by_length(all), 3.5});
  }
  double t_max = 0.0;
  double r_max = 0.0;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      t_max = std::max(t_max, p.summary.translation_pct);
      r_max = std::max(r_max, p.summary.rotation_deg_per_100m);
    }
  SvgDocument svg(1100, 530 + 20.0 * static_cast<double>(series.size()));  // legend below the panels
  svg.text(80, 30, "KITTI error vs segment length", 17, Anchor::Start, "#222", 0.0, true);
  const Interval lengths{50, 850};
  const PlotPanel trans(90, 70, 420, 370, lengths, nice_interval({0, std::max(t_max * 1.1, 1e-3)}));
  const PlotPanel rot(640, 70, 420, 370, lengths, nice_interval({0, std::max(r_max * 1.1, 1e-3)}));
  trans.draw_frame(svg, "segment length [m]", "translation error [%]");
  rot.draw_frame(svg, "segment length [m]", "rotation error [deg/100 m]");
  for (const auto& s : series) {
    std::vector<Eigen::Vector2d> tp, rp;
    for (const auto& p : s.points) {
      tp.emplace_back(trans.px(p.length_m), trans.py(p.summary.translation_pct));
      rp.emplace_back(rot.px(p.length_m), rot.py(p.summary.rotation_deg_per_100m));
    }
    svg.polyline(tp, s.colour, s.width);
    svg.polyline(rp, s.colour, s.width);
    for (std::size_t k = 0; k < tp.size(); ++k) {
      svg.circle(tp[k].x(), tp[k].y(), 3.5, s.colour);
      svg.circle(rp[k].x(), rp[k].y(), 3.5, s.colour);
    }
  }
  std::vector<LegendEntry> entries;
  for (const auto& s : series) entries.push_back({s.name, s.colour});
  legend(svg, trans.left() + 8, 515, entries);
  svg.text(80, 50,
           printf_string("pooled over %zu segments: %.3f %% / %.3f deg/100 m (step %zu frames)", report.pooled.segments,
                         report.pooled.translation_pct, report.pooled.rotation_deg_per_100m, report.step),
           13, Anchor::Start, "#444");
  return svg.str();
}

std::vector<std::filesystem::path> write_plots(const EvalReport& report, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw EvalError(dir.string() + ": cannot create plot folder (" + ec.message() + ")");
  std::vector<std::filesystem::path> written;
  auto save = [&](const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file);
    out << text;
    if (!out) throw EvalError(file.string() + ": cannot write");
    written.push_back(file);
  };
  for (const auto& s : report.sequences) {
    std::string safe = s.name;
    std::replace_if(safe.begin(), safe.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_'; }, '_');
    save(dir / ("trajectory_" + safe + ".svg"), trajectory_svg(s));
  }
  const std::string errors = segment_error_svg(report);
  if (!errors.empty()) save(dir / "segment_errors.svg", errors);
  return written;
}

}  // namespace cfear::eval
