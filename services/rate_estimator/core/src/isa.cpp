#include "flydar/rate_estimator/isa.hpp"

#include "x86_64_v3_features.hpp"

#ifndef FLYDAR_RATE_ISA_NAME
#define FLYDAR_RATE_ISA_NAME "baseline"
#endif

namespace flydar::rate {

const char* build_isa() { return FLYDAR_RATE_ISA_NAME; }

bool build_isa_supported(std::string* why) {
#if defined(FLYDAR_RATE_ISA_X86_64_V3) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  std::string missing;
#define FLYDAR_MISSING(name) \
  if (!__builtin_cpu_supports(name)) missing += " " name;
  FLYDAR_X86_64_V3_FEATURES(FLYDAR_MISSING)
#undef FLYDAR_MISSING
  if (!missing.empty()) {
    if (why)
      *why = "the rate estimator was built for x86-64-v3 (FLYDAR_RATE_ISA) and this CPU lacks" + missing +
             ": rebuild with -DFLYDAR_RATE_ISA=baseline";
    return false;
  }
#else
  (void)why;
#endif
  return true;
}

}  // namespace flydar::rate
