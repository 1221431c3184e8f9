#pragma once
// The CPU features beyond baseline x86-64 that the rate estimators' -march=x86-64-v3 code needs,
// checked before that code runs: at configure time by cmake/cpu_has_x86_64_v3.cpp (the try_run of
// FLYDAR_RATE_ISA=auto) and at run time by isa.cpp (make_estimator). One list for both:
// FLYDAR_X86_64_V3_FEATURES(X) expands X("name") for each __builtin_cpu_supports name.
#define FLYDAR_X86_64_V3_FEATURES(X) X("avx2") X("fma") X("bmi2")
