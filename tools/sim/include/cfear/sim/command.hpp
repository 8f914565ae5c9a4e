#pragma once
// `cfear sim`: generate a simulated Navtech sequence in Oxford format (or print its intensity
// statistics next to a real scan's).
namespace CLI {
class App;
}

namespace cfear::sim {

void add_sim_command(CLI::App& app);

}  // namespace cfear::sim
