#pragma once
// The daemon's two GPIO outputs, behind an interface so tests can use a fake:
//  - heartbeat: toggled once per processed scan (feeds an external window watchdog);
//  - fault: asserted while odometry is invalid or the radar is lost. Wired active-low and
//    open-drain, so a dead process or a cut wire reads as a fault.
// Both calls are made from the output thread, on lines requested at start-up: no allocation.
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace cfear::gpio {

class Outputs {
 public:
  virtual ~Outputs() = default;
  virtual void set_heartbeat(bool level) noexcept = 0;
  virtual void set_fault(bool asserted) noexcept = 0;
};

// Does nothing (GPIO disabled, the default).
class NullOutputs final : public Outputs {
 public:
  void set_heartbeat(bool) noexcept override {}
  void set_fault(bool) noexcept override {}
};

// Records what the daemon did; readable from another thread.
class FakeOutputs final : public Outputs {
 public:
  void set_heartbeat(bool level) noexcept override {
    if (level != heartbeat_.load()) toggles_.fetch_add(1);
    heartbeat_.store(level);
  }
  void set_fault(bool asserted) noexcept override {
    if (asserted != fault_.load()) fault_changes_.fetch_add(1);
    fault_.store(asserted);
  }
  std::uint64_t heartbeat_toggles() const noexcept { return toggles_.load(); }
  bool fault() const noexcept { return fault_.load(); }
  std::uint64_t fault_changes() const noexcept { return fault_changes_.load(); }

 private:
  std::atomic<bool> heartbeat_{false};
  std::atomic<bool> fault_{true};  // a line starts asserted, like the real one
  std::atomic<std::uint64_t> toggles_{0};
  std::atomic<std::uint64_t> fault_changes_{0};
};

struct GpioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Real lines through libgpiod 1.6's C API. `chip` is a name, path or number ("gpiochip0");
// a line offset of -1 leaves that output unused. The fault line starts asserted.
// Throws GpioError naming the chip/line when a request fails.
std::unique_ptr<Outputs> open_gpiod(const std::string& chip, int heartbeat_line, int fault_line,
                                    const std::string& consumer = "cfeard");

}  // namespace cfear::gpio
