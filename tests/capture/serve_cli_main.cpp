// A minimal front end with only `serve` and `record`, so the capture tests can run the real
// commands as child processes (signals, exit codes) without depending on the full `cfear` tool.
#include <CLI/CLI.hpp>

#include "cfear/serve/command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cfear serve/record (test front end)"};
  app.require_subcommand(1);
  cfear::serve::add_serve_command(app);
  cfear::serve::add_record_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
