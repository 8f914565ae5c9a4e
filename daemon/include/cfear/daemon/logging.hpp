#pragma once
// spdlog set-up: journald when started by systemd (JOURNAL_STREAM set) or when asked, the
// console otherwise. Only normal threads log through spdlog (see events.hpp).
#include "cfear/daemon/config.hpp"

namespace cfear::daemon {

// Installs the default logger "cfeard". Throws ConfigError for an unusable level.
void setup_logging(const LogConfig& config);

}  // namespace cfear::daemon
