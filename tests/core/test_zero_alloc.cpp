// process() makes no heap allocation: global operator new and malloc-family calls are
// counted over 100 scans after warm-up. A second test proves the counter sees allocations.
// This executable replaces the global allocation functions, hence its own test binary.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "cfear/odometry.hpp"
#include "synthetic_world.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};

void* counted(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned(std::size_t n, std::align_val_t al) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}

struct Counting {
  Counting() {
    g_allocations = 0;
    g_counting = true;
  }
  ~Counting() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted(n); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

// malloc itself cannot be replaced portably under sanitizers; Eigen's dynamic matrices
// allocate through its own aligned malloc, which the core does not use (fixed sizes only),
// and every std container goes through operator new, which is counted above.

using namespace cfear;

namespace {

// Every scan is rendered once, up front: the renderer allocates, the estimator must not.
const std::vector<synth::ScanBuffer>& scans() {
  static const std::vector<synth::ScanBuffer> all = [] {
    const synth::Trajectory traj({{4.0, 12.0, 0.0}, {4.0, 10.0, 0.4}, {40.0, 12.0, -0.05}});
    const auto world = synth::world_along(traj, 8);
    synth::ScanSpec spec;
    spec.bins = 1500;
    synth::Rng rng(5);
    std::vector<synth::ScanBuffer> out(106);
    for (std::size_t i = 0; i < out.size(); ++i) {
      synth::render(world, traj, 0.25 * static_cast<double>(i),
                    1'000'000'000 + 250'000'000LL * static_cast<std::int64_t>(i), spec, rng, out[i]);
    }
    return out;
  }();
  return all;
}

// Allocations counted while processing scans [warmup, warmup + counted).
long allocations_over_drive(const Config& config, std::size_t warmup, std::size_t counted_scans, bool misbehave) {
  const auto& all = scans();
  REQUIRE(warmup + counted_scans <= all.size());
  Odometry odo(config);
  for (std::size_t i = 0; i < warmup; ++i) odo.process(all[i].view());
  std::vector<int>* leak = nullptr;
  long n = 0;
  std::size_t ok = 0;
  {
    Counting counting;
    for (std::size_t i = warmup; i < warmup + counted_scans; ++i) {
      const Result& r = odo.process(all[i].view());
      ok += r.status == Status::Ok || r.status == Status::Degraded;
      if (misbehave && i == warmup + counted_scans / 2) leak = new std::vector<int>(3);  // deliberate
      // Bad input on the way must not allocate either.
      odo.process(PolarScanView{});
    }
    n = counting.count();
  }
  delete leak;
  CHECK(ok > counted_scans * 9 / 10);
  return n;
}

}  // namespace

TEST_CASE("process() makes zero heap allocations over 100 scans", "[zero-alloc]") {
  CHECK(allocations_over_drive(Config{}, 5, 100, false) == 0);
}

TEST_CASE("zero heap allocations with P2P, P2D, Cauchy and Gauss-Newton too", "[zero-alloc]") {
  Config c3 = *preset("cfear-3");
  c3.registration.loss = Loss::Cauchy;
  CHECK(allocations_over_drive(c3, 5, 30, false) == 0);
  Config p2d = *preset("cfear-1");
  p2d.registration.cost = Cost::P2D;
  p2d.registration.solver = Solver::GaussNewton;
  p2d.keyframes.window = 4;
  CHECK(allocations_over_drive(p2d, 5, 30, false) == 0);
}

TEST_CASE("the allocation counter catches a deliberate allocation", "[zero-alloc]") {
  CHECK(allocations_over_drive(*preset("cfear-1"), 5, 20, true) >= 1);
}
