// PoseFile on a full filesystem (/dev/full: every write fails with ENOSPC) reports the failure
// instead of dropping it silently; the output thread counts and logs it (pose_file_errors).
#include <catch2/catch.hpp>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cfear/daemon/pose_file.hpp"

using cfear::daemon::PoseFile;

TEST_CASE("PoseFile::write is false with ENOSPC on a full device, true on a normal file") {
  const cfear::Pose2 pose{1.0, 2.0, 0.5};
  {
    PoseFile full("/dev/full", PoseFile::Format::Tum);
    errno = 0;
    CHECK_FALSE(full.write(1'000'000'000, pose));
    CHECK(errno == ENOSPC);
    CHECK_FALSE(full.write(2'000'000'000, pose));  // and again: the stream is not stuck in a silent error state
  }
  const auto path = std::filesystem::temp_directory_path() / "cfear-pose-file-test.tum";
  {
    PoseFile ok(path.string(), PoseFile::Format::Tum);
    CHECK(ok.write(1'000'000'000, pose));
    CHECK(ok.write(2'000'000'000, pose));
  }
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  CHECK(lines == 2);
  std::filesystem::remove(path);
}
