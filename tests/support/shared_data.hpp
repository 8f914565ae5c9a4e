#pragma once
// Locating ../shared/data/real. Tests that need it call require_shared_data(): when the
// folder is absent (a user's fresh clone) the whole executable exits 77 after saying why,
// and ctest reports it as skipped, never as passed.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace cfear::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("CFEAR_SHARED_DIR")) return env;
  return CFEAR_SHARED_DIR;
}

inline std::filesystem::path real_data(const std::string& file) {
  return shared_dir() / "data" / "real" / file;
}

inline std::filesystem::path require_shared_data(const std::string& file) {
  const auto path = real_data(file);
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "SKIPPED: %s is absent (set CFEAR_SHARED_DIR to the shared/ folder)\n",
                 path.c_str());
    std::exit(77);
  }
  return path;
}

}  // namespace cfear::test
