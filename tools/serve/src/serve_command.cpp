// `cfear serve`: command-line front end of FakeRadar, and the choice of its scan source.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <memory>

#include "cfear/capture/capture_source.hpp"
#include "cfear/datasets/sources.hpp"
#include "cfear/serve/command.hpp"
#include "cfear/serve/fake_radar.hpp"
#include "stop_signal.hpp"
#ifdef CFEAR_SERVE_HAVE_SIM
#include "cfear/sim/sequence.hpp"
#endif

namespace cfear::serve {

namespace {

struct ServeArgs {
  FakeRadarOptions radar;
  bool fast = false;
  std::string capture, oxford, boreas, mulran, mulran_ray, polar;
  std::uint16_t capture_port = 6317;
  bool sim = false;
  std::string sim_world = "urban", sim_sensor = "cts350x";
  std::uint64_t sim_seed = 1;
  double sim_length_m = 300.0, sim_duration_s = 0.0;
  std::string port_file;
  std::string stats_json;
};

void write_stats_json(const FakeRadarStats& s, const std::string& path) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("--stats-json " + path + ": cannot write");
  const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::fprintf(f,
               "{\"scans\": %llu, \"scans_delivered\": %llu, \"packets\": %llu, \"keep_alives\": %llu, "
               "\"bytes_sent\": %llu, \"clients_accepted\": %llu, \"clients_refused\": %llu, "
               "\"clients_dropped_slow\": %llu, \"loops\": %llu, \"faults_injected\": %llu, \"last_stamp_ns\": %lld, \"bytes_unsent_at_stop\": %llu}\n",
               u(s.scans), u(s.scans_delivered), u(s.packets), u(s.keep_alives), u(s.bytes_sent), u(s.clients_accepted),
               u(s.clients_refused), u(s.clients_dropped_slow), u(s.loops), u(s.faults_injected),
               static_cast<long long>(s.last_stamp_ns), u(s.bytes_unsent_at_stop));
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("--stats-json " + path + ": cannot write");
}

FakeRadar::SourceFactory make_factory(const ServeArgs& a) {
  int chosen = !a.capture.empty() + !a.oxford.empty() + !a.boreas.empty() + !a.mulran.empty() +
               !a.mulran_ray.empty() + !a.polar.empty() + a.sim;
  if (chosen != 1)
    throw std::runtime_error("give exactly one source: --capture, --oxford, --boreas, --mulran, --mulran-ray, "
                             "--polar or --sim");
  using Source = std::unique_ptr<datasets::RadarSource>;
  if (!a.capture.empty()) {
    capture::CaptureOptions o;
    o.radar_port = a.capture_port;
    return [path = a.capture, o]() -> Source { return std::make_unique<capture::CaptureSource>(path, o); };
  }
  if (!a.oxford.empty()) return [p = a.oxford]() -> Source { return datasets::open_oxford(p); };
  if (!a.boreas.empty()) return [p = a.boreas]() -> Source { return datasets::open_boreas(p); };
  if (!a.mulran.empty()) return [p = a.mulran]() -> Source { return datasets::open_mulran_polar(p); };
  if (!a.mulran_ray.empty()) return [p = a.mulran_ray]() -> Source { return datasets::open_mulran_ray(p); };
  if (!a.polar.empty()) {
    return [p = a.polar]() -> Source { return datasets::open_polar_png(p, datasets::PolarPngOptions{}); };
  }
#ifdef CFEAR_SERVE_HAVE_SIM
  sim::SequenceSpec spec;
  const auto world = sim::parse_world_kind(a.sim_world);
  if (!world) throw std::runtime_error("unknown --sim-world '" + a.sim_world + "'");
  spec.world = *world;
  spec.seed = a.sim_seed;
  spec.length_m = a.sim_length_m;
  spec.duration_s = a.sim_duration_s;
  spec.sensor = a.sim_sensor;
  auto sequence = std::make_shared<const sim::Sequence>(spec);
  return [sequence]() -> Source { return std::make_unique<sim::SimSource>(sequence); };
#else
  throw std::runtime_error("--sim: this build has no simulator");
#endif
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand("serve", "Fake Navtech radar: serve scans over the Colossus TCP protocol");
  cmd->add_option("--bind", args->radar.bind_address,
                  "Address to listen on (default 127.0.0.1; another address only when given here)");
  cmd->add_option("--port", args->radar.port, "TCP port (0 = any free port)")->capture_default_str();
  cmd->add_option("--port-file", args->port_file, "Write the bound port number to this file");
  cmd->add_option("--capture", args->capture, "Source: native capture, pcap/pcapng or .colraw file");
  cmd->add_option("--capture-port", args->capture_port, "Radar TCP port inside a pcap")->capture_default_str();
  cmd->add_option("--oxford", args->oxford, "Source: Oxford Radar RobotCar sequence folder");
  cmd->add_option("--boreas", args->boreas, "Source: Boreas radar folder");
  cmd->add_option("--mulran", args->mulran, "Source: MulRan sequence (polar PNGs)");
  cmd->add_option("--mulran-ray", args->mulran_ray, "Source: MulRan ray CSV file or folder");
  cmd->add_option("--polar", args->polar, "Source: folder of polar PNGs (rows = azimuths)");
  cmd->add_flag("--sim", args->sim, "Source: the simulator, rendering scans on the fly");
  cmd->add_option("--sim-world", args->sim_world, "Simulated world (urban, suburban, open-road, tunnel, parking)")
      ->capture_default_str();
  cmd->add_option("--sim-seed", args->sim_seed, "Simulator seed")->capture_default_str();
  cmd->add_option("--sim-length", args->sim_length_m, "Simulated route length, m")->capture_default_str();
  cmd->add_option("--sim-duration", args->sim_duration_s, "Simulated duration, s (0 = whole route)");
  cmd->add_option("--sim-sensor", args->sim_sensor, "Simulated sensor preset")->capture_default_str();
  cmd->add_flag("--fast", args->fast, "As fast as the clients read, instead of real time");
  cmd->add_option("--speed", args->radar.speed, "Real-time factor")->capture_default_str();
  cmd->add_flag("--loop", args->radar.loop, "Start the source again at its end");
  cmd->add_flag("--restamp", args->radar.restamp, "Stamp packets with the wall clock, not the source");
  cmd->add_option("--stamp-origin-ns", args->radar.stamp_origin_ns,
                  "With --restamp: the first packet's stamp (UNIX ns) instead of the wall clock (continues a radar clock)");
  cmd->add_option("--scans", args->radar.max_scans, "Serve at most this many scans per pass");
  cmd->add_option("--max-clients", args->radar.max_clients, "Simultaneous clients")->capture_default_str();
  cmd->add_option_function<std::size_t>(
      "--client-queue-mb", [args](std::size_t mb) { args->radar.client_queue_limit = mb << 20; },
      "Real time: drop a client further behind than this many MiB (default 8)");
  auto& f = args->radar.faults;
  cmd->add_option("--drop-after", f.drop_after, "Fault: close every connection after packet N (once)");
  cmd->add_option("--garbage-every", f.garbage_every, "Fault: junk bytes before every Nth packet");
  cmd->add_option("--truncate-at", f.truncate_at, "Fault: cut packet N short");
  cmd->add_option("--stall-at", f.stall_at, "Fault: after packet N send nothing for --stall-ms");
  cmd->add_option("--stall-ms", f.stall_ms, "Stall length, ms")->capture_default_str();
  cmd->add_option("--starve-at", f.starve_at,
                  "Fault: after packet N neither send nor read for --starve-ms (a process not scheduled)");
  cmd->add_option("--starve-ms", f.starve_ms, "Starvation length, ms")->capture_default_str();
  cmd->add_option("--reset-sweep-at", f.reset_sweep_at, "Fault: restart the sweep counter at packet N");
  cmd->add_option("--duplicate-every", f.duplicate_every, "Fault: send every Nth packet twice");
  cmd->add_option("--reorder-every", f.reorder_every, "Fault: swap every Nth packet with the next");
  auto& h = args->radar.health_faults;
  cmd->add_option("--health-unhealthy-at", h.unhealthy_at,
                  "Health fault: from packet N the die temperature reads 95 C, status UNHEALTHY");
  cmd->add_option("--not-transmitting-at", h.not_transmitting_at, "Health fault: from packet N transmitting = false");
  cmd->add_option("--rotation-hz", h.rotation_hz, "Health fault: report this rotation rate (Hz) in Health")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--clock-step-at", f.clock_step_at, "Fault: step the radar clock at packet N (once) …");
  cmd->add_option("--clock-step-ms", f.clock_step_ms, "… by this many ms (negative: backwards)");
  cmd->add_option("--stats-json", args->stats_json, "At the end, write the closing line's counts as JSON to this file");
  cmd->callback([args] {
    try {
      const auto& stop = install_stop_signals();
      args->radar.realtime = !args->fast;
      FakeRadar radar(args->radar, make_factory(*args));
      if (!args->port_file.empty()) {
        const std::string tmp = args->port_file + ".tmp";
        std::ofstream(tmp) << radar.port() << "\n";
        std::rename(tmp.c_str(), args->port_file.c_str());  // readers never see a half-written file
      }
      const FakeRadarStats s = radar.run(stop);
      std::fprintf(stderr,
                   "cfear serve: %llu scans, %llu packets, %llu keep-alives, %llu health, %llu clients (%llu refused, "
                   "%llu too slow), %llu faults injected\n",
                   static_cast<unsigned long long>(s.scans), static_cast<unsigned long long>(s.packets),
                   static_cast<unsigned long long>(s.keep_alives), static_cast<unsigned long long>(s.health_messages),
                   static_cast<unsigned long long>(s.clients_accepted),
                   static_cast<unsigned long long>(s.clients_refused),
                   static_cast<unsigned long long>(s.clients_dropped_slow),
                   static_cast<unsigned long long>(s.faults_injected));
      if (!args->stats_json.empty()) write_stats_json(s, args->stats_json);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cfear serve: error: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace cfear::serve
