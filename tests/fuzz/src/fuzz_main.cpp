// libFuzzer entry point; FLYDAR_FUZZ_TARGET names the harness (see targets.hpp).
#include "flydar/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flydar::fuzz::FLYDAR_FUZZ_TARGET(flydar::fuzz::Input(data, size));
  return 0;
}
