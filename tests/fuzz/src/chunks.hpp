#pragma once
// Splits a fuzz input into the chunks a stream parser is fed: the first byte picks the chunk
// size (1..256), so the fuzzer also explores how frames straddle read() boundaries.
#include <algorithm>
#include <cstddef>

#include "flydar/fuzz/targets.hpp"

namespace flydar::fuzz {

template <typename F>
void for_each_chunk(Input data, F&& f) {
  if (data.empty()) return;
  const std::size_t chunk = std::size_t{data[0]} + 1;
  Input rest = data.subspan(1);
  while (!rest.empty()) {
    const std::size_t n = std::min(chunk, rest.size());
    f(rest.first(n));
    rest = rest.subspan(n);
  }
}

}  // namespace flydar::fuzz
