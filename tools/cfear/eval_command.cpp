// `cfear eval`: accuracy of estimated trajectories against ground truth.
#include <CLI/CLI.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>

#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "cfear/eval/evaluation.hpp"
#include "cfear/eval/plots.hpp"
#include "commands.hpp"

namespace cfear::cli {
namespace {

struct EvalArgs {
  std::vector<std::string> gt, est, gt_times, est_times, names;
  std::string gt_format = "auto", est_format = "auto";
  std::size_t step = 10;
  double max_gap_s = 1.0;
  std::string json, plot_dir;
};

eval::Trajectory load(const std::string& file, const std::string& format, const std::vector<std::string>& times,
                      std::size_t index) {
  auto trajectory = eval::read_trajectory(file, *eval::parse_pose_format(format));
  if (!times.empty()) {
    try {
      trajectory.stamp_ns = datasets::read_times_file(times[index]);
      datasets::require_increasing(trajectory.stamp_ns, times[index]);
    } catch (const datasets::SourceError& e) {
      throw eval::EvalError(e.what());
    }
    if (trajectory.stamp_ns.size() != trajectory.poses.size())
      throw eval::EvalError(times[index] + ": " + std::to_string(trajectory.stamp_ns.size()) + " stamps for " +
                            std::to_string(trajectory.poses.size()) + " poses in " + file);
  }
  return trajectory;
}

std::string default_name(const std::string& est_file) {
  const std::filesystem::path p(est_file);
  const std::string parent = p.parent_path().filename().string();
  return parent.empty() ? p.stem().string() : parent;
}

void run(const EvalArgs& a) {
  if (a.gt.size() != a.est.size())
    throw eval::EvalError("give as many --est as --gt files (" + std::to_string(a.gt.size()) + " vs " +
                          std::to_string(a.est.size()) + ")");
  auto check_count = [&](const std::vector<std::string>& list, const char* flag) {
    if (!list.empty() && list.size() != a.gt.size())
      throw eval::EvalError(std::string(flag) + " must be given once per --gt/--est pair");
  };
  check_count(a.gt_times, "--gt-times");
  check_count(a.est_times, "--est-times");
  check_count(a.names, "--name");
  if (a.step == 0) throw eval::EvalError("--step must be >= 1");
  if (!(a.max_gap_s > 0.0) || !std::isfinite(a.max_gap_s)) throw eval::EvalError("--max-gap must be > 0");

  eval::EvalOptions options;
  options.step = a.step;
  options.max_gap_ns = static_cast<std::int64_t>(std::llround(a.max_gap_s * 1e9));
  std::vector<eval::SequenceResult> sequences;
  for (std::size_t i = 0; i < a.gt.size(); ++i) {
    const auto gt = load(a.gt[i], a.gt_format, a.gt_times, i);
    const auto est = load(a.est[i], a.est_format, a.est_times, i);
    const std::string name = a.names.empty() ? default_name(a.est[i]) : a.names[i];
    sequences.push_back(eval::evaluate_sequence(name, gt, est, options));
  }
  const auto report = eval::make_report(std::move(sequences), options);
  std::cout << eval::format_report(report);
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << eval::report_json(report);
    if (!out) throw eval::EvalError(a.json + ": cannot write");
  }
  if (!a.plot_dir.empty()) {
    for (const auto& file : eval::write_plots(report, a.plot_dir)) std::cerr << "eval: wrote " << file.string() << '\n';
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "Accuracy of estimated trajectories against ground truth (KITTI metric, RPE, ATE)");
  cmd->footer(
      "KITTI odometry metric as the devkit computes it: segments of 100..800 m measured on the\n"
      "ground truth, starting every --step frames; translation in %, rotation in deg/100 m. Both the\n"
      "mean over all segments pooled (the devkit's number) and the mean of per-sequence means are\n"
      "printed. RPE over consecutive frames; ATE = position RMSE after a least-squares SE(2)\n"
      "alignment. Stamped files (TUM, dataset ground truth, or KITTI with a times file) are\n"
      "associated by time, interpolating the ground truth; unstamped ones frame by frame.");
  const auto formats = CLI::IsMember({"auto", "kitti", "tum", "oxford", "boreas", "mulran"});
  cmd->add_option("--gt", args->gt, "Ground-truth pose file (repeat for several sequences)")->required()->take_all();
  cmd->add_option("--est", args->est, "Estimated pose file, one per --gt")->required()->take_all();
  cmd->add_option("--gt-format", args->gt_format, "kitti, tum, oxford, boreas, mulran or auto")
      ->check(formats)->capture_default_str();
  cmd->add_option("--est-format", args->est_format, "Like --gt-format")->check(formats)->capture_default_str();
  cmd->add_option("--gt-times", args->gt_times, "Times file (one stamp per line) for each KITTI --gt")->take_all();
  cmd->add_option("--est-times", args->est_times, "Times file for each KITTI --est (replay writes times.txt)")
      ->take_all();
  cmd->add_option("--name", args->names, "Sequence name for each pair (default: the --est file's folder)")
      ->take_all();
  cmd->add_option("--step", args->step, "KITTI start-frame step in frames")->capture_default_str();
  cmd->add_option("--max-gap", args->max_gap_s, "Do not interpolate ground truth across gaps longer than this (s)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Also write the results as JSON to this file");
  cmd->add_option("--plot", args->plot_dir, "Write SVG plots (trajectory, error vs segment length) to this folder");
  cmd->callback([args] {
    try {
      run(*args);
    } catch (const std::exception& e) {
      std::cerr << "cfear eval: error: " << e.what() << '\n';
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace cfear::cli
