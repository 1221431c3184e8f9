// Configure-time check (services/rate_estimator/core/CMakeLists.txt): exit 0 when the build
// machine's CPU has what -march=x86-64-v3 code needs of it for the rate estimators.
#include "x86_64_v3_features.hpp"

int main() {
  __builtin_cpu_init();
  bool ok = true;
#define FLYDAR_REQUIRE(name) ok = ok && __builtin_cpu_supports(name);
  FLYDAR_X86_64_V3_FEATURES(FLYDAR_REQUIRE)
#undef FLYDAR_REQUIRE
  return ok ? 0 : 1;
}
