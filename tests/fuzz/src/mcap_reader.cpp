// Fuzz harness: the MCAP reader (read_everything is shared with common/mcap's corruption tests).
#include "flydar/fuzz/targets.hpp"
#include "reader_fuzz.hpp"

namespace flydar::fuzz {

void mcap_reader(Input data) { (void)mcap::read_everything(mcap::ByteSpan(data.data(), data.size())); }

}  // namespace flydar::fuzz
