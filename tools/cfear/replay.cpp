#include "replay.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ostream>

#include "cfear/assembly/reset_rule.hpp"
#include "cfear/capture/capture_source.hpp"
#include "cfear/odometry.hpp"
#include "replay_writer.hpp"
#include "stage_clock.hpp"

namespace cfear::cli {
namespace {

using Seconds = std::chrono::duration<double>;

// A single-line CSV field: no commas or line breaks.
std::string csv_field(std::string text) {
  std::replace_if(text.begin(), text.end(), [](char c) { return c == ',' || c == '\n' || c == '\r'; }, ';');
  return text;
}

void count_status(ReplaySummary& summary, Status status) {
  switch (status) {
    case Status::Ok: ++summary.ok; break;
    case Status::Initialising: ++summary.initialising; break;
    case Status::Degraded: ++summary.degraded; break;
    case Status::PredictionOnly: ++summary.prediction_only; break;
    case Status::InvalidInput: ++summary.invalid_input; break;
  }
}

// "\r"-refreshed on a terminal, a plain line every 100 scans otherwise (logs stay readable).
class Progress {
 public:
  Progress(std::ostream& log, bool enabled, std::size_t total)
      : log_(log), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0), total_(total) {}

  void update(std::size_t done, const ReplaySummary& summary, Status last) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (tty_ ? now - last_ < std::chrono::milliseconds(200) : done % 100 != 0) return;
    last_ = now;
    print(done, summary, last);
    if (!tty_) log_ << '\n';
  }
  void finish(std::size_t done, const ReplaySummary& summary, Status last) {
    if (!enabled_) return;
    print(done, summary, last);
    log_ << '\n';
  }

 private:
  void print(std::size_t done, const ReplaySummary& summary, Status last) {
    const double elapsed = Seconds(std::chrono::steady_clock::now() - start_).count();
    char line[200];
    std::snprintf(line, sizeof(line), "%sreplay: scan %zu%s%s  %.1f scans/s  last %s  dropped %zu", tty_ ? "\r" : "",
                  done, total_ ? "/" : "", total_ ? std::to_string(total_).c_str() : "",
                  elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0, to_string(last), summary.dropped);
    log_ << line << std::flush;
  }

  std::ostream& log_;
  bool enabled_;
  bool tty_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

ReplaySummary run_replay(const ReplayOptions& options, std::ostream& log) {
  if (options.out_dir.empty()) throw ReplayError("no output folder given (--out DIR)");
  auto source = open_source(options.source);
  const Config config = make_config(options, source->sensor());
  const SteadyStageClock clock;
  Odometry odometry(config, &clock);
  ReplayWriter writer(options.out_dir);

  ReplaySummary summary;
  std::vector<double> totals;
  totals.reserve(source->size_hint());
  Progress progress(log, options.progress, options.max_scans ? options.max_scans : source->size_hint());
  datasets::OwnedScan scan;
  Status last = Status::Initialising;
  const bool capture = options.source.kind == DatasetKind::Capture;
  assembly::ResetRule resets(static_cast<std::int64_t>(options.reset_gap_ms) * 1'000'000);
  const auto start = std::chrono::steady_clock::now();
  // --first-scan: start mid-sequence, e.g. to see the estimator start at speed.
  for (std::size_t skipped = 0; skipped < options.first_scan; ++skipped) {
    if (!source->next(scan)) throw ReplayError("--first-scan " + std::to_string(options.first_scan) +
                                               ": the sequence has only " + std::to_string(skipped) + " scans");
  }
  for (std::size_t index = 0; options.max_scans == 0 || index < options.max_scans; ++index) {
    const auto read_start = std::chrono::steady_clock::now();
    bool more = false;
    try {
      more = source->next(scan);
    } catch (const datasets::SourceError& e) {
      if (!options.skip_bad_scans) throw;
      const double read_ms = Seconds(std::chrono::steady_clock::now() - read_start).count() * 1e3;
      log << "\nreplay: dropped scan " << index << ": " << e.what() << '\n';
      writer.write_row(index, 0, nullptr, read_ms, csv_field(e.what()).c_str());
      ++summary.dropped;
      continue;
    }
    if (!more) break;
    const double read_ms = Seconds(std::chrono::steady_clock::now() - read_start).count() * 1e3;
    const auto view = scan.view();
    if (capture && resets.before(reference_time_ns(view), scan.restart) != assembly::ResetRule::Reason::None) {
      odometry.reset();
      ++summary.resets;
    }
    const Result& result = odometry.process(view);
    if (result.status != Status::InvalidInput) resets.processed(reference_time_ns(view));
    const std::int64_t stamp = result.stamp_ns != 0 ? result.stamp_ns : reference_time_ns(view);
    writer.write_pose(result, stamp);
    writer.write_row(index, scan.scan_stamp_ns, &result, read_ms, "");
    ++summary.scans;
    count_status(summary, result.status);
    totals.push_back(static_cast<double>(result.timings.total_ns) * 1e-6);
    last = result.status;
    progress.update(summary.scans + summary.dropped, summary, last);
  }
  writer.flush();
  progress.finish(summary.scans + summary.dropped, summary, last);
  if (const auto* c = dynamic_cast<const capture::CaptureSource*>(source.get())) {
    for (const std::string& info : c->radar_info()) log << "replay: " << info << '\n';
    for (const std::string& note : c->notes()) log << "replay: note: " << note << '\n';
    const capture::CaptureStats st = c->stats();
    log << "replay: capture (" << capture::to_string(c->format()) << "): " << st.rotations.scans << " scans, "
        << st.rotations.dropped_incomplete << " incomplete dropped, " << st.rotations.missing_azimuths
        << " azimuths missing, " << st.rotations.sweep_resets << " radar restarts, " << summary.resets
        << " estimator resets, " << st.fft_16bit << " 16-bit packets reduced to 8 bits\n";
  }
  summary.wall_s = Seconds(std::chrono::steady_clock::now() - start).count();
  if (!totals.empty()) {
    auto middle = totals.begin() + static_cast<std::ptrdiff_t>(totals.size() / 2);
    std::nth_element(totals.begin(), middle, totals.end());
    summary.median_total_ms = *middle;
  }
  return summary;
}

}  // namespace cfear::cli
