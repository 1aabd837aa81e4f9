#include "router/tools/terminal_progress.h"

#include <catch2/catch.hpp>

namespace evr {
namespace {

TEST_CASE("Progress: the time left at the pace so far", "[tools]") {
  CHECK(TimeLeft(60, 0.25) == ", 3m00s left");
  CHECK(TimeLeft(10, 0.5) == ", 0m10s left");
  CHECK(TimeLeft(1800, 0.25) == ", 1h30m left");
  // Too early to tell, or done: nothing.
  CHECK(TimeLeft(1, 0.5).empty());
  CHECK(TimeLeft(100, 0.005).empty());
  CHECK(TimeLeft(100, 1.0).empty());
}

}  // namespace
}  // namespace evr
