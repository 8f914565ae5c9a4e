#pragma once
// `cfear serve` (a fake Navtech radar) and `cfear record` (a native-capture recorder); the
// `cfear` tool registers both.
namespace CLI {
class App;
}

namespace cfear::serve {

void add_serve_command(CLI::App& app);
void add_record_command(CLI::App& app);

}  // namespace cfear::serve
