// Replays every committed fuzz input (seed corpora and crash regressions) through the harnesses,
// so a fixed crash stays fixed in the normal (and sanitizer) unit suite without clang.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "flydar/fuzz/targets.hpp"

namespace flydar::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t replay(const Target& t, const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::is_directory(dir)) return n;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename().string().starts_with(".")) continue;
    SCOPED_TRACE(entry.path().string());
    const auto bytes = read_bytes(entry.path());
    EXPECT_NO_THROW(t.run(Input(bytes.data(), bytes.size())));
    ++n;
  }
  return n;
}

TEST(FuzzCorpus, EveryTargetHasASeedCorpusAndReplaysIt) {
  for (const Target& t : targets()) {
    SCOPED_TRACE(t.name);
    const fs::path root = fs::path(FLYDAR_FUZZ_DIR);
    const std::size_t seeds = replay(t, root / "corpus" / t.name);
    EXPECT_GE(seeds, 1u) << "no seed corpus in tests/fuzz/corpus/" << t.name;
    const std::size_t regressions = replay(t, root / "regressions" / t.name);
    std::printf("%-16s %zu seeds, %zu crash regressions replayed\n", t.name, seeds, regressions);
  }
}

TEST(FuzzCorpus, EmptyAndTinyInputsAreHandled) {
  const std::vector<std::uint8_t> inputs[] = {{}, {0x00}, {0xff}, {0xfd, 0x09}, {0xa5, 0x5a}, {'#', '\n'}};
  for (const Target& t : targets()) {
    for (const auto& in : inputs) EXPECT_NO_THROW(t.run(Input(in.data(), in.size()))) << t.name;
  }
}

}  // namespace
}  // namespace flydar::fuzz
