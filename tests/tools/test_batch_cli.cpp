// The tools as batch jobs (issue 14 item 6), through the real executables: --version of cfear
// and cfeard (with the revision cmake baked in), exit status per failure class, no "\r"
// progress in redirected logs, and the machine-readable summaries next to the printed figures.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "cfear/version.hpp"
#include "temp_dir.hpp"

using Catch::Matchers::Contains;

namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Run {
  int status = -1;
  std::string out, err;
};

// `exe args`, stdout and stderr redirected to files (as a scheduler does).
Run run(const std::string& exe, const std::string& args, const cfear::test::TempDir& tmp) {
  const auto out = tmp / "stdout.txt", err = tmp / "stderr.txt";
  const std::string command = exe + " " + args + " > " + out.string() + " 2> " + err.string() + " < /dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

Run run_cfear(const std::string& args, const cfear::test::TempDir& tmp) { return run(CFEAR_CLI_PATH, args, tmp); }

}  // namespace

TEST_CASE("cfear --version and cfeard --version print the version and the source revision") {
  cfear::test::TempDir tmp;
  REQUIRE(std::string(cfear::kSourceRevision) != "");
  const Run a = run_cfear("--version", tmp);
  CHECK(a.status == 0);
  CHECK_THAT(a.out, Contains(std::string("cfear ") + cfear::kVersion) && Contains(cfear::kSourceRevision));
  const Run d = run(CFEARD_PATH, "--version", tmp);
  CHECK(d.status == 0);
  CHECK_THAT(d.out, Contains(std::string("cfeard ") + cfear::kVersion) && Contains(cfear::kSourceRevision));
}

TEST_CASE("cfear exit status: 0 success, 1 bad input data, 64 usage error") {
  cfear::test::TempDir tmp;
  CHECK(run_cfear("--help", tmp).status == 0);
  // Usage errors: unknown command, unknown option, a value out of range, a missing option.
  CHECK(run_cfear("frobnicate", tmp).status == 64);
  CHECK(run_cfear("replay --no-such-option", tmp).status == 64);
  CHECK(run_cfear("sim --length-m 1 --out " + (tmp / "s").string(), tmp).status == 64);
  CHECK(run_cfear("sim", tmp).status == 64);
  CHECK(run_cfear("serve --port notanumber --sim", tmp).status == 64);
  // The run failed: input that does not exist or is not a sequence.
  const Run bad = run_cfear("replay --oxford " + (tmp / "absent").string() + " --out " + (tmp / "o").string(), tmp);
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Contains("absent"));
  CHECK(run_cfear("can-decode " + (tmp / "absent.log").string(), tmp).status == 1);
  CHECK(run_cfear("serve --oxford " + (tmp / "absent").string(), tmp).status == 1);
}

TEST_CASE("cfear sim into a redirected log: no carriage-return progress line, a JSON summary") {
  cfear::test::TempDir tmp;
  const Run r = run_cfear("sim --world posts --length-m 60 --out " + (tmp / "seq").string() + " --summary-json " +
                          (tmp / "sim.json").string(),
                      tmp);
  REQUIRE(r.status == 0);
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK_THAT(r.err, Contains("sim: wrote"));
  const std::string json = slurp(tmp / "sim.json");
  CHECK_THAT(json, Contains("\"world\": \"posts\"") && Contains("\"scans\": ") && Contains("\"length_m\": "));

  // cfear replay of it writes its closing figures as summary.json too.
  const Run replay = run_cfear("replay --oxford " + (tmp / "seq").string() + " --out " + (tmp / "out").string(), tmp);
  REQUIRE(replay.status == 0);
  const std::string summary = slurp(tmp / "out" / "summary.json");
  CHECK_THAT(summary, Contains("\"scans\": ") && Contains("\"dropped\": 0") && Contains("\"median_total_ms\": "));
  // The printed scan count and the JSON one agree.
  const auto at = replay.err.find(" scans in ");
  REQUIRE(at != std::string::npos);
  const auto start = replay.err.rfind(' ', at - 1) + 1;
  CHECK_THAT(summary, Contains("\"scans\": " + replay.err.substr(start, at - start) + ","));
}

TEST_CASE("cfeard: the start-up log line names version and revision, --summary-json at SIGTERM") {
  cfear::test::TempDir tmp;
  {
    // No radar listens on this port: cfeard keeps trying to connect until SIGTERM.
    std::ofstream(tmp / "c.toml") << "[radar]\nport = 9\nreconnect_max_ms = 200\n[log]\nsink = \"console\"\n";
  }
  const Run r = run("timeout --preserve-status -s TERM 1.5 " + std::string(CFEARD_PATH),
                    "--config " + (tmp / "c.toml").string() + " --summary-json " + (tmp / "s.json").string(), tmp);
  CHECK(r.status == 0);
  CHECK_THAT(r.err, Contains(std::string("cfeard ") + cfear::kVersion + " (" + cfear::kSourceRevision + ") started"));
  const std::string json = slurp(tmp / "s.json");
  CHECK_THAT(json, Contains("\"revision\": \"" + std::string(cfear::kSourceRevision) + "\"") &&
                       Contains("\"scans\": 0") && Contains("\"supervisor_stalls\": 0"));
  CHECK(json.find("\"connect_failures\": 0,") == std::string::npos);  // it did try, and failed

  // An unwritable summary path is an error at exit, not silence.
  const Run bad = run("timeout --preserve-status -s TERM 1 " + std::string(CFEARD_PATH),
                      "--config " + (tmp / "c.toml").string() + " --summary-json /nonexistent/dir/s.json", tmp);
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Contains("--summary-json"));
}
