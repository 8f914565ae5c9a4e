// cfear-sim: the `cfear sim` subcommand as a standalone program (for scripts and development
// builds that do not build the whole `cfear` tool).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "cfear/sim/command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cfear-sim: Navtech radar simulator"};
  app.require_subcommand(1);
  cfear::sim::add_sim_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cfear-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
