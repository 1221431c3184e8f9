// libFuzzer entry point for the MCAP reader (cmake -DFLYDAR_FUZZ=ON with clang): every input must
// end in a result or a FormatError, never a crash, a hang or an unbounded allocation. The unit
// test corrupt_test.cpp runs the same function over deterministic mutations.
#include "reader_fuzz.hpp"

#include "flydar/mcap/reader.hpp"

namespace flydar::mcap {

std::uint64_t read_everything(ByteSpan data) {
  std::uint64_t n = 0;
  for (bool scan : {false, true}) {
    try {
      ReaderOptions o;
      o.force_scan = scan;
      o.max_record_bytes = 64ull << 20;
      Reader r(Bytes(data.begin(), data.end()), o);
      n += r.metadata().size() + r.attachments().size();
      auto cursor = r.messages();
      MessageView v;
      while (cursor.next(v)) n += v.message.data.size() + 1;
      n += r.verify().size();
    } catch (const FormatError&) {
      ++n;
    }
  }
  return n;
}

}  // namespace flydar::mcap

#ifdef FLYDAR_FUZZ_MAIN
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)flydar::mcap::read_everything(flydar::mcap::ByteSpan(data, size));
  return 0;
}
#endif
