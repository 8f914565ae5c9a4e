#pragma once
// Running the real `cfear` executable from a test: its stdout and stderr go to files in the
// test's temporary folder. The including target defines CFEAR_CLI_PATH.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_dir.hpp"

namespace cfear::test {

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `cfear <args>`; returns its exit status (-1: killed by a signal), its stderr in `err`.
inline int run_cli(const std::string& args, const TempDir& tmp, std::string& err) {
  const auto err_file = tmp / "stderr.txt";
  const std::string command = std::string(CFEAR_CLI_PATH) + " " + args + " > " + (tmp / "stdout.txt").string() +
                              " 2> " + err_file.string();
  const int status = std::system(command.c_str());
  err = slurp(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace cfear::test
