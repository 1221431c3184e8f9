// Configure-time check (services/rate_estimator/core/CMakeLists.txt): exit 0 when the build
// machine's CPU has what -march=x86-64-v3 code needs of it for the rate estimators.
int main() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") ? 0 : 1;
}
