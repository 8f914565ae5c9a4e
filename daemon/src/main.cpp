// cfeard: the radar odometry daemon.
//   cfeard                      built-in defaults (see config/cfeard.toml)
//   cfeard --config FILE        run with FILE
//   cfeard --check-config FILE  validate FILE and exit (0, or 78 with the error)
//   cfeard --version            version and source revision, exit 0
//   --summary-json FILE         at exit, write the counters as JSON (batch jobs, the soak test)
// Exit codes: 0 clean stop (SIGTERM/SIGINT), 78 configuration error or a configured feature
// the system does not permit (EX_CONFIG: systemd should not restart), 1 anything else
// (a capture that turned corrupt part-way, a fatal runtime error).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include <spdlog/spdlog.h>

#include "cfear/daemon/config.hpp"
#include "cfear/daemon/daemon.hpp"
#include "cfear/daemon/logging.hpp"
#include "cfear/daemon/summary.hpp"
#include "cfear/version.hpp"

namespace {

cfear::daemon::Daemon* g_daemon = nullptr;

extern "C" void on_signal(int) {
  if (g_daemon != nullptr) g_daemon->request_stop();
}

int usage(const char* argv0, int code) {
  std::fprintf(code == 0 ? stdout : stderr,
               "usage: %s [--config FILE] [--summary-json FILE] | --check-config FILE | --version | --help\n"
               "Real-time CFEAR radar odometry daemon: Navtech radar (TCP) -> pose/velocity on CAN.\n"
               "  --summary-json FILE  at exit, write every counter as one JSON object to FILE\n"
               "Exit status: 0 stopped by SIGTERM/SIGINT (or a capture fully replayed); 78 configuration\n"
               "error or a configured feature the system does not permit (do not restart); 1 other failure\n"
               "(a capture corrupt part-way, a fatal runtime error).\n",
               argv0);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cfear::daemon;
  std::string config_path, summary_path;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage(argv[0], 0);
    if (arg == "--version") {
      std::printf("cfeard %s (%s, %s)\n", cfear::kVersion, cfear::kSourceRevision, cfear::kBuildType);
      return 0;
    }
    if (arg == "--summary-json" && i + 1 < argc) {
      summary_path = argv[++i];
      continue;
    }
    if ((arg == "--config" || arg == "--check-config") && i + 1 < argc) {
      config_path = argv[++i];
      check_only = check_only || arg == "--check-config";
    } else {
      std::fprintf(stderr, "cfeard: unknown argument '%s'\n", arg.c_str());
      return usage(argv[0], kExitConfig);
    }
  }

  DaemonConfig config;
  try {
    config = config_path.empty() ? default_config() : load_config(config_path);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "cfeard: configuration error: %s\n", e.what());
    return kExitConfig;
  }
  if (check_only) {
    std::printf("%s: configuration OK\n", config_path.c_str());
    return 0;
  }

  try {
    setup_logging(config.log);
    Daemon daemon(std::move(config));
    g_daemon = &daemon;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    const int rc = daemon.run();
    g_daemon = nullptr;
    if (!summary_path.empty()) {
      if (const std::string err = write_summary_json(daemon.counters(), summary_path); !err.empty()) {
        spdlog::error("--summary-json: {}", err);
        return rc == 0 ? 1 : rc;
      }
    }
    return rc;
  } catch (const StartError& e) {
    spdlog::critical("cannot start: {}", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
}
