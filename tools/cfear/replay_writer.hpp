#pragma once
// The files a replay writes, one line per scan as it goes (a long replay that is interrupted
// still leaves valid files behind).
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "cfear/result.hpp"

namespace cfear::cli {

class ReplayWriter {
 public:
  // Creates out_dir if needed; throws ReplayError naming a file that cannot be written.
  explicit ReplayWriter(const std::filesystem::path& out_dir);

  void write_pose(const Result& result, std::int64_t stamp_ns);
  // One CSV row per scan read; `result` null for a scan dropped before the estimator.
  void write_row(std::size_t index, std::int64_t scan_stamp_ns, const Result* result, double read_ms,
                 const char* drop_reason);
  void flush();

 private:
  std::ofstream kitti_, times_, tum_, csv_;
};

}  // namespace cfear::cli
