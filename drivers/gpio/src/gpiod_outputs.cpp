// GPIO outputs via libgpiod 1.6's C API: lines are requested once; set_value() in the loop
// does not allocate (the C++ binding's line::set_value does).
#include <gpiod.h>

#include <cerrno>
#include <cstring>

#include "cfear/gpio/outputs.hpp"

namespace cfear::gpio {
namespace {

class GpiodOutputs final : public Outputs {
 public:
  GpiodOutputs(const std::string& chip, int heartbeat_line, int fault_line, const std::string& consumer) {
    chip_ = gpiod_chip_open_lookup(chip.c_str());
    if (chip_ == nullptr) throw GpioError("gpio.chip " + chip + ": cannot open: " + std::strerror(errno));
    try {
      if (heartbeat_line >= 0)
        heartbeat_ = request(chip, heartbeat_line, consumer, 0, 0, "gpio.heartbeat_line");
      if (fault_line >= 0)
        fault_ = request(chip, fault_line, consumer,
                         GPIOD_LINE_REQUEST_FLAG_OPEN_DRAIN | GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW, 1,
                         "gpio.fault_line");
    } catch (...) {
      release();
      throw;
    }
  }
  ~GpiodOutputs() override { release(); }
  GpiodOutputs(const GpiodOutputs&) = delete;
  GpiodOutputs& operator=(const GpiodOutputs&) = delete;

  void set_heartbeat(bool level) noexcept override {
    if (heartbeat_ != nullptr) gpiod_line_set_value(heartbeat_, level ? 1 : 0);
  }
  void set_fault(bool asserted) noexcept override {
    if (fault_ != nullptr) gpiod_line_set_value(fault_, asserted ? 1 : 0);
  }

 private:
  gpiod_line* request(const std::string& chip, int offset, const std::string& consumer, int flags,
                      int initial, const char* key) {
    gpiod_line* line = gpiod_chip_get_line(chip_, static_cast<unsigned>(offset));
    if (line == nullptr)
      throw GpioError(std::string(key) + " " + std::to_string(offset) + " on " + chip + ": " + std::strerror(errno));
    if (gpiod_line_request_output_flags(line, consumer.c_str(), flags, initial) < 0)
      throw GpioError(std::string(key) + " " + std::to_string(offset) + " on " + chip +
                      ": request failed: " + std::strerror(errno));
    return line;
  }
  void release() noexcept {
    if (heartbeat_ != nullptr) gpiod_line_release(heartbeat_);
    if (fault_ != nullptr) gpiod_line_release(fault_);
    if (chip_ != nullptr) gpiod_chip_close(chip_);
    heartbeat_ = fault_ = nullptr;
    chip_ = nullptr;
  }

  gpiod_chip* chip_ = nullptr;
  gpiod_line* heartbeat_ = nullptr;
  gpiod_line* fault_ = nullptr;
};

}  // namespace

std::unique_ptr<Outputs> open_gpiod(const std::string& chip, int heartbeat_line, int fault_line,
                                    const std::string& consumer) {
  return std::make_unique<GpiodOutputs>(chip, heartbeat_line, fault_line, consumer);
}

}  // namespace cfear::gpio
