#pragma once
// When the estimator starts over: before a scan the radar restarted for (the assembler's
// `reset` flag), and before a scan more than reset_gap after the last processed one (a long
// outage: the motion prior is meaningless). One rule for cfeard's odometry thread and for
// `cfear replay --capture`, so both reset at the same scans and give the same poses.
#include <cstdint>
#include <cstdlib>

namespace cfear::assembly {

class ResetRule {
 public:
  enum class Reason : std::uint8_t { None, Restart, Gap };

  explicit ResetRule(std::int64_t reset_gap_ns) noexcept : gap_ns_(reset_gap_ns) {}

  // Before processing a scan whose reference time is `stamp_ns`.
  Reason before(std::int64_t stamp_ns, bool restart) const noexcept {
    if (restart) return Reason::Restart;
    if (have_last_ && std::llabs(stamp_ns - last_ns_) > gap_ns_) return Reason::Gap;
    return Reason::None;
  }
  // After the estimator accepted the scan (not for invalid input).
  void processed(std::int64_t stamp_ns) noexcept {
    have_last_ = true;
    last_ns_ = stamp_ns;
  }
  std::int64_t last_ns() const noexcept { return last_ns_; }

 private:
  std::int64_t gap_ns_;
  bool have_last_ = false;
  std::int64_t last_ns_ = 0;
};

}  // namespace cfear::assembly
