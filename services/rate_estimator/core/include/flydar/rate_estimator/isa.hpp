#pragma once
// The instruction set the estimators were compiled for (CMake FLYDAR_RATE_ISA; see
// services/rate_estimator/README.md "Throughput"): "x86-64-v3" (AVX2 and FMA: Eigen's 4-wide fused
// multiply-adds; 0.81x the time per update) or "baseline". This file's code is always compiled for
// the baseline, so the check itself runs on any x86-64.
#include <string>

namespace flydar::rate {

const char* build_isa();
// True when this CPU can run the estimators as built; otherwise false with what is missing in why.
bool build_isa_supported(std::string* why = nullptr);

}  // namespace flydar::rate
