// Live mode without a DDS implementation on this branch yet: a clear runtime error.
#include <spdlog/spdlog.h>

#include "live.hpp"

namespace flydar::slam {

int run_live(const SlamConfig&, const cli::CommonOptions&) {
  spdlog::error("live mode needs the common/dds implementation, which is not built in; use --input FILE");
  return cli::kExitRuntime;
}

}  // namespace flydar::slam
