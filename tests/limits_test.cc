#include "wip/limits.h"

#include <cmath>

#include "test_utilities/matchers.h"

namespace wip {
namespace {

TEST(Limits, CountsOutsideTheirRangeNameTheFieldAndTheRange) {
  EXPECT_NO_THROW(limits::RequireCount("steps", 2, 2, 10));
  EXPECT_NO_THROW(limits::RequireCount("steps", 10, 2, 10));
  EXPECT_INVALID_ARGUMENT(limits::RequireCount("steps", 11, 2, 10), "steps", "steps = 11", "[2, 10]");
  EXPECT_INVALID_ARGUMENT(limits::RequireCount("steps", -1, 2, 10), "steps", "steps = -1");
}

TEST(Limits, RunLengthHasAFloorAndACeiling) {
  EXPECT_NO_THROW(limits::RequireRunLength("tau", limits::kMinTau));
  EXPECT_NO_THROW(limits::RequireRunLength("tau", limits::kMaxTau));
  EXPECT_INVALID_ARGUMENT(limits::RequireRunLength("tau", 1e-320), "tau", "[1e-06, 1e+06]");
  EXPECT_INVALID_ARGUMENT(limits::RequireRunLength("tau", std::nan("")), "tau", "not a finite number",
                          "[1e-06, 1e+06]");
}

TEST(Limits, OutputSpacingAdmitsTenMillionSamplesAndNoMore) {
  EXPECT_NO_THROW(limits::RequireOutputSpacing("dt_out", 0.0, 100.0));  // no trajectory
  EXPECT_NO_THROW(limits::RequireOutputSpacing("dt_out", 100.0 / 1e7, 100.0));
  EXPECT_INVALID_ARGUMENT(limits::RequireOutputSpacing("dt_out", 100.0 / 1e7 * 0.99, 100.0), "dt_out",
                          "10000000 samples", "[1e-05, inf)");
  EXPECT_INVALID_ARGUMENT(limits::RequireOutputSpacing("dt_out", -1.0, 100.0), "dt_out", "dt_out = -1");
  EXPECT_INVALID_ARGUMENT(limits::RequireOutputSpacing("dt_out", INFINITY, 100.0), "dt_out",
                          "not a finite number");
}

TEST(Limits, ARunThatWouldExceedMemoryIsRefusedWithTheEstimate) {
  const double available = limits::AvailableMemory();
  EXPECT_GT(available, 1e6);
  EXPECT_NO_THROW(limits::RequireMemory("grid", 1e6));
  EXPECT_INVALID_ARGUMENT(limits::RequireMemory("grid", 2e18), "grid", "about 2e+09 GB", "allowed at most");
}

}  // namespace
// A window whose cells coincide (subnormal, or an ulp wide) is refused; a narrow real one is not.
TEST(Limits, AnAxisTheGridCannotTellApartIsRefusedWithTheSmallestWidth) {
  EXPECT_INVALID_ARGUMENT(limits::RequireAxis("alpha_dot", "alpha-dot", 1e-320, 2e-320, 200),
                          "alpha_dot", "too narrow for 200 cells", "allowed HI - LO >= 2e-10");
  EXPECT_INVALID_ARGUMENT(limits::RequireAxis("alpha", "alpha", 1.0, std::nextafter(1.0, 2.0), 1),
                          "alpha", "too narrow");
  EXPECT_INVALID_ARGUMENT(limits::RequireAxis("x", "x axis", 1.0, 1.0, 5), "x", "is empty");
  EXPECT_NO_THROW(limits::RequireAxis("alpha", "alpha", 1e-3, 2e-3, 1000));
}

}  // namespace wip
