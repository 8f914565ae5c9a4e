// The real cfeard binary as a subprocess: exit codes, --check-config, built-in defaults,
// and a clean stop within 1 s on SIGTERM / SIGINT.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "support/daemon_harness.hpp"

using namespace cfear::test;
using Clock = std::chrono::steady_clock;

namespace {

struct Child {
  pid_t pid = -1;
  std::string stderr_path = temp_path("stderr");
};

Child spawn(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    const int err = ::open(c.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(err, 2);
    ::dup2(err, 1);
    for (const auto& e : env) ::putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(CFEARD_PATH));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(CFEARD_PATH, argv.data());
    ::_exit(127);
  }
  return c;
}

int wait_exit(pid_t pid, int timeout_ms) {
  const auto until = Clock::now() + std::chrono::milliseconds(timeout_ms);
  int status = 0;
  while (Clock::now() < until) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("cfeard --check-config accepts the documented file") {
  Child c = spawn({"--check-config", std::string(CFEAR_SOURCE_DIR) + "/config/cfeard.toml"});
  CHECK(wait_exit(c.pid, 10000) == 0);
}

TEST_CASE("cfeard exits 78 (EX_CONFIG) naming key and line for a bad configuration") {
  const std::string path = write_temp("bad.toml", "[radar]\nport = 6317\n\n[budget]\nbudget_msec = 5\n");
  Child c = spawn({"--check-config", path});
  CHECK(wait_exit(c.pid, 10000) == 78);
  CHECK_THAT(slurp(c.stderr_path), Catch::Contains(path + ":5") && Catch::Contains("budget.budget_msec"));
  Child run = spawn({"--config", path});
  CHECK(wait_exit(run.pid, 10000) == 78);
  Child missing = spawn({"--config", "/nonexistent/cfeard.toml"});
  CHECK(wait_exit(missing.pid, 10000) == 78);
  CHECK_THAT(slurp(missing.stderr_path), Catch::Contains("/nonexistent/cfeard.toml"));
}

TEST_CASE("cfeard exits 78 when a configured feature is unavailable (SocketCAN on a kernel without CAN)") {
  const int probe = ::socket(29 /* PF_CAN */, SOCK_RAW, 1 /* CAN_RAW */);
  if (probe >= 0) {
    ::close(probe);
    WARN("this kernel has SocketCAN; the no-CAN error path is not reachable here");
    return;
  }
  const std::string path = write_temp("can.toml", "[can]\nsinks = [\"socketcan:can0\"]\n[radar]\nport = 1\n");
  Child c = spawn({"--config", path});
  CHECK(wait_exit(c.pid, 10000) == 78);
  CHECK_THAT(slurp(c.stderr_path), Catch::Contains("socketcan:can0") && Catch::Contains("no SocketCAN"));
}

TEST_CASE("cfeard with built-in defaults: READY=1 without a radar, clean exit within 1 s on SIGTERM and SIGINT") {
  for (int sig : {SIGTERM, SIGINT}) {
    NotifySocket notify;
    Child c = spawn({}, {"NOTIFY_SOCKET=" + notify.path()});  // no arguments: built-in defaults
    REQUIRE(wait_for([&] { return notify.count("READY=1") == 1; }, 10000));
    REQUIRE(wait_for([&] { return notify.count("STATUS=") >= 1; }, 5000));
    const auto t0 = Clock::now();
    ::kill(c.pid, sig);
    const int rc = wait_exit(c.pid, 5000);
    const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
    INFO("signal " << sig << ", exit after " << took << " ms; output:\n" << slurp(c.stderr_path));
    CHECK(rc == 0);
    CHECK(took < 1000);
    CHECK(wait_for([&] { return notify.count("STOPPING=1") == 1; }, 1000));
  }
}

TEST_CASE("cfeard real-time options: applied, or refused with exit 78 and the reason") {
  const std::string path = write_temp("rt.toml", "[realtime]\npriority = 10\ncpu = 0\nlock_memory = true\n"
                                                 "[radar]\nport = 1\n");
  NotifySocket notify;
  Child c = spawn({"--config", path}, {"NOTIFY_SOCKET=" + notify.path()});
  // Either it runs (the system permits SCHED_FIFO, pinning and mlockall) or it says why not.
  const bool ready = wait_for([&] { return notify.count("READY=1") == 1; }, 5000);
  if (ready) {
    ::kill(c.pid, SIGTERM);
    CHECK(wait_exit(c.pid, 5000) == 0);
  } else {
    CHECK(wait_exit(c.pid, 5000) == 78);
    CHECK_THAT(slurp(c.stderr_path), Catch::Contains("realtime."));
  }
}
