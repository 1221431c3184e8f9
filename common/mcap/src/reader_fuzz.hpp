#pragma once
// Reads everything an input offers, both through the summary and by the scan (internal; the fuzz
// target and the corruption tests use it). Returns a count that depends on what was read.
#include <cstdint>

#include "flydar/mcap/records.hpp"

namespace flydar::mcap {

std::uint64_t read_everything(ByteSpan data);

}  // namespace flydar::mcap
