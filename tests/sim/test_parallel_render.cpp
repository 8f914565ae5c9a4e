// Rendering and writing a sequence on several threads (render_scans): the files do not depend on
// the number of threads, progress counts up on the calling thread, and the first failure stops
// the work. Also run under TSan (label concurrency).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "cfear/sim/oxford_writer.hpp"
#include "cfear/sim/sequence.hpp"
#include "sim_test_helpers.hpp"

using namespace cfear::sim;
using cfear::sim::test::temp_dir;
namespace fs = std::filesystem;

namespace {
SequenceSpec parking_spec() {
  SequenceSpec s;
  s.world = WorldKind::Parking;
  s.seed = 21;
  s.duration_s = 3.0;
  s.sensor = "cir204";
  s.moving_vehicles = 4;
  return s;
}
}  // namespace

TEST_CASE("a sequence written on one thread or on three is the same, file for file") {
  SequenceSpec spec = parking_spec();
  spec.crossing_vehicles = 2;
  auto seq = std::make_shared<const Sequence>(spec);
  const fs::path one = temp_dir("jobs1");
  const fs::path three = temp_dir("jobs3");
  std::vector<std::size_t> progress;
  bool on_caller = true;
  write_oxford_sequence(seq, one, {}, 1);
  write_oxford_sequence(
      seq, three,
      [&, caller = std::this_thread::get_id()](const WriteProgress& p) {
        on_caller = on_caller && std::this_thread::get_id() == caller;
        progress.push_back(p.done);
      },
      3);
  CHECK(on_caller);
  REQUIRE(progress.size() == seq->scan_count());
  for (std::size_t i = 0; i < progress.size(); ++i) CHECK(progress[i] == i + 1);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(one)) {
    if (!e.is_regular_file()) continue;
    const auto other = three / fs::relative(e.path(), one);
    REQUIRE(fs::exists(other));
    std::ifstream a(e.path(), std::ios::binary);
    std::ifstream b(other, std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    CHECK(bytes_a == bytes_b);
    ++files;
  }
  CHECK(files == seq->scan_count() + 5);  // PNGs, radar.timestamps, three ground truths, sequence.txt
  fs::remove_all(one);
  fs::remove_all(three);
}

TEST_CASE("a scan that cannot be written stops the writer with the file named") {
  auto seq = std::make_shared<const Sequence>(parking_spec());
  const fs::path dir = temp_dir("readonly");
  fs::create_directories(dir / "radar" / (std::to_string(seq->ground_truth(1).stamp_ns / 1000) + ".png"));
  CHECK_THROWS_WITH(write_oxford_sequence(seq, dir, {}, 2), Catch::Contains(".png"));
  fs::remove_all(dir);
}
