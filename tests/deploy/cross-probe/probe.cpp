// Runs on arm64 (under qemu-aarch64-static): each library answers with its own code.
// Exit status = number of failed checks.
#include <gpiod.h>
#include <pcap/pcap.h>
#include <png.h>
#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <Eigen/Dense>
#include <climits>
#include <cstdio>
#include <string>
#include <toml++/toml.h>

namespace {
int failures = 0;
void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}
}  // namespace

int main() {
  static_assert(sizeof(void*) == 8);
  check(CHAR_MIN == 0, "plain char is unsigned (aarch64 ABI; signed on x86-64)");
  Eigen::Matrix2d m;
  m << 1, 2, 3, 4;
  check(m.determinant() > -2.0001 && m.determinant() < -1.9999, "Eigen determinant");
  check(toml::parse("k = 12")["k"].value_or(0) == 12, "toml++ parse");
  check(sd_booted() >= 0, "libsystemd sd_booted");
  check(std::string(gpiod_version_string()).rfind("1.6", 0) == 0, "libgpiod 1.6");
  check(std::string(pcap_lib_version()).find("libpcap") != std::string::npos, "libpcap version");
  check(png_access_version_number() >= 10600, "libpng 1.6");
  check(spdlog::level::to_string_view(spdlog::level::info) == "info", "spdlog level names");
  return failures;
}
