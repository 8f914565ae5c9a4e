// GPIO outputs: the fake records what the daemon does; the libgpiod path names what failed.
#include <catch2/catch.hpp>

#include "cfear/gpio/outputs.hpp"

using namespace cfear::gpio;

TEST_CASE("fake GPIO counts heartbeat toggles and fault changes, starting asserted") {
  FakeOutputs g;
  CHECK(g.fault());
  g.set_heartbeat(true);
  g.set_heartbeat(false);
  g.set_heartbeat(false);  // no edge
  CHECK(g.heartbeat_toggles() == 2);
  g.set_fault(false);
  g.set_fault(false);
  g.set_fault(true);
  CHECK(g.fault_changes() == 2);
  CHECK(g.fault());
}

TEST_CASE("libgpiod: a missing chip is an error naming it") {
  CHECK_THROWS_WITH(open_gpiod("cfear-no-such-chip", 3, 4), Catch::Contains("cfear-no-such-chip"));
}
