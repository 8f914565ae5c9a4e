// The eval report as a table (for people) and JSON (for scripts).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "cfear/eval/evaluation.hpp"

namespace cfear::eval {
namespace {

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  std::va_list copy;
  va_copy(copy, args);
  const int size = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(static_cast<std::size_t>(size > 0 ? size : 0), '\0');
  std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += format("\\u%04x", static_cast<unsigned>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double value) {
  return std::isfinite(value) ? format("%.9g", value) : "null";
}

std::string json_kitti(const KittiSummary& s) {
  if (s.segments == 0) return "null";
  return format("{\"segments\": %zu, \"translation_pct\": %s, \"rotation_deg_per_100m\": %s}", s.segments,
                json_number(s.translation_pct).c_str(), json_number(s.rotation_deg_per_100m).c_str());
}

}  // namespace

std::string format_report(const EvalReport& report) {
  std::string out;
  out += format("%-24s %7s %9s %8s %9s %12s %9s %9s %9s\n", "sequence", "frames", "length_m", "dist_%", "trans_%",
                "rot_deg/100m", "rpe_m", "rpe_deg", "ate_m");
  for (const auto& s : report.sequences) {
    const std::string t = s.has_segments() ? format("%.3f", s.kitti.translation_pct) : "-";
    const std::string r = s.has_segments() ? format("%.3f", s.kitti.rotation_deg_per_100m) : "-";
    out += format("%-24s %7zu %9.1f %8.3f %9s %12s %9.4f %9.4f %9.3f\n", s.name.c_str(), s.pairs.est.size(),
                  s.length_m, s.distance_error_pct, t.c_str(), r.c_str(), s.rpe.mean_translation_m,
                  s.rpe.mean_rotation_deg, s.ate.rmse_m);
  }
  out += format("\n%-24s %7s %10s %10s %10s %10s %10s %10s %10s %10s %10s\n", "per-pair (RPE)", "pairs", "mean_m",
                "median_m", "max_m", "mean_deg", "median_deg", "max_deg", "first_m", "first_deg", "est_len_m");
  for (const auto& s : report.sequences)
    out += format("%-24s %7zu %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f %10.2f\n", s.name.c_str(),
                  s.rpe.pairs, s.rpe.mean_translation_m, s.rpe.median_translation_m, s.rpe.max_translation_m,
                  s.rpe.mean_rotation_deg, s.rpe.median_rotation_deg, s.rpe.max_rotation_deg,
                  s.rpe.first_translation_m, s.rpe.first_rotation_deg, s.est_length_m);
  for (const auto& s : report.sequences) {
    if (!s.has_segments()) out += s.no_segment_message() + "\n";
    if (s.pairs.dropped > 0)
      out += format("%s: %zu estimates outside the ground truth's time span or in a gap were not used\n",
                    s.name.c_str(), s.pairs.dropped);
  }
  if (report.pooled.segments > 0) {
    out += format("KITTI (step %zu, lengths 100-800 m), pooled over %zu segments: %.3f %% / %.3f deg/100m\n",
                  report.step, report.pooled.segments, report.pooled.translation_pct,
                  report.pooled.rotation_deg_per_100m);
    out += format("KITTI mean of %zu per-sequence means: %.3f %% / %.3f deg/100m\n",
                  report.sequences_with_segments, report.sequence_mean.translation_pct,
                  report.sequence_mean.rotation_deg_per_100m);
  }
  return out;
}

std::string report_json(const EvalReport& report) {
  std::string out = "{\n";
  out += format("  \"kitti_step\": %zu,\n", report.step);
  out += "  \"kitti_pooled\": " + json_kitti(report.pooled) + ",\n";
  out += "  \"kitti_sequence_mean\": " + json_kitti(report.sequence_mean) + ",\n";
  out += "  \"sequences\": [";
  for (std::size_t i = 0; i < report.sequences.size(); ++i) {
    const auto& s = report.sequences[i];
    out += i == 0 ? "\n" : ",\n";
    out += "    {\"name\": " + json_string(s.name);
    out += format(", \"frames\": %zu, \"dropped\": %zu, \"length_m\": %s, \"est_length_m\": %s, "
                  "\"distance_error_pct\": %s",
                  s.pairs.est.size(), s.pairs.dropped, json_number(s.length_m).c_str(),
                  json_number(s.est_length_m).c_str(), json_number(s.distance_error_pct).c_str());
    out += ",\n     \"kitti\": " + json_kitti(s.kitti);
    if (!s.has_segments()) out += ", \"kitti_message\": " + json_string(s.no_segment_message());
    out += ",\n     \"kitti_by_length\": [";
    const auto lengths = summarize_by_length(s.segments);
    for (std::size_t k = 0; k < lengths.size(); ++k)
      out += format("%s{\"length_m\": %.0f, \"segments\": %zu, \"translation_pct\": %s, \"rotation_deg_per_100m\": %s}",
                    k == 0 ? "" : ", ", lengths[k].length_m, lengths[k].summary.segments,
                    json_number(lengths[k].summary.translation_pct).c_str(),
                    json_number(lengths[k].summary.rotation_deg_per_100m).c_str());
    out += "],\n";
    const auto& e = s.rpe;
    out += format("     \"rpe\": {\"pairs\": %zu, \"mean_translation_m\": %s, \"median_translation_m\": %s, "
                  "\"max_translation_m\": %s, \"rmse_translation_m\": %s, \"mean_rotation_deg\": %s, "
                  "\"median_rotation_deg\": %s, \"max_rotation_deg\": %s, \"first_translation_m\": %s, "
                  "\"first_rotation_deg\": %s, \"later_mean_translation_m\": %s, \"later_mean_rotation_deg\": %s},\n",
                  e.pairs, json_number(e.mean_translation_m).c_str(), json_number(e.median_translation_m).c_str(),
                  json_number(e.max_translation_m).c_str(), json_number(e.rmse_translation_m).c_str(),
                  json_number(e.mean_rotation_deg).c_str(), json_number(e.median_rotation_deg).c_str(),
                  json_number(e.max_rotation_deg).c_str(), json_number(e.first_translation_m).c_str(),
                  json_number(e.first_rotation_deg).c_str(), json_number(e.later_mean_translation_m).c_str(),
                  json_number(e.later_mean_rotation_deg).c_str());
    out += format("     \"ate\": {\"alignment\": \"se2\", \"poses\": %zu, \"rmse_m\": %s, \"max_m\": %s}}",
                  s.ate.poses, json_number(s.ate.rmse_m).c_str(), json_number(s.ate.max_m).c_str());
  }
  out += "\n  ]\n}\n";
  return out;
}

}  // namespace cfear::eval
