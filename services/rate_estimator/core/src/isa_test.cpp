#include "flydar/rate_estimator/isa.hpp"

#include <gtest/gtest.h>

#include <string>

#include "flydar/rate_estimator/config.hpp"

using namespace flydar::rate;

TEST(BuildIsa, TheBuildMachineRunsWhatItBuilt) {
  // FLYDAR_RATE_ISA=auto picks x86-64-v3 only when the build machine has it, and the tests run
  // where they were built: the check must pass here, and make_estimator must start.
  const std::string isa = build_isa();
  EXPECT_TRUE(isa == "x86-64-v3" || isa == "baseline") << isa;
  std::string why;
  EXPECT_TRUE(build_isa_supported(&why)) << why;
  EXPECT_TRUE(why.empty());
  RateEstimatorConfig c;
  EXPECT_NE(make_estimator(c), nullptr);
}
