// cfear: the command-line tool. Each subcommand registers itself on the app; commands that
// live in other libraries (sim, serve/record) are compiled in when those libraries exist.
#include <CLI/CLI.hpp>

#include "commands.hpp"
#ifdef CFEAR_HAVE_SIM
#include "cfear/sim/command.hpp"
#endif
#ifdef CFEAR_HAVE_SERVE
#include "cfear/serve/command.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"cfear - CFEAR radar odometry: offline replay, evaluation and tools"};
  app.require_subcommand(1);
  app.footer("Run 'cfear <command> --help' for the options of a command.");
  cfear::cli::add_replay_command(app);
  cfear::cli::add_eval_command(app);
#ifdef CFEAR_HAVE_CAN_DECODE
  cfear::cli::add_can_decode_command(app);
#endif
#ifdef CFEAR_HAVE_SIM
  cfear::sim::add_sim_command(app);
#endif
#ifdef CFEAR_HAVE_SERVE
  cfear::serve::add_serve_command(app);
  cfear::serve::add_record_command(app);
#endif
  CLI11_PARSE(app, argc, argv);
  return 0;
}
