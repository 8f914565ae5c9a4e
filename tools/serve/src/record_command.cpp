// `cfear record`: command-line front end of the native-capture recorder.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cfear/serve/command.hpp"
#include "cfear/serve/recorder.hpp"
#include "stop_signal.hpp"

namespace cfear::serve {

void add_record_command(CLI::App& app) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand("record", "Record a Navtech radar (or cfear serve) to a native capture");
  cmd->add_option("--host", o->host, "Radar address")->capture_default_str();
  cmd->add_option("--port", o->port, "Radar TCP port")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Capture file to write")->required();
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0 = until stopped)");
  cmd->add_option("--packets", o->max_packets, "Stop after this many FFT packets");
  cmd->add_option("--connect-timeout", o->connect_timeout_s, "Seconds")->capture_default_str();
  cmd->callback([o] {
    try {
      record(*o, install_stop_signals());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cfear record: error: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace cfear::serve
