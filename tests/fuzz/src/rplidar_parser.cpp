// Fuzz harness: RPLIDAR response/measurement stream parser, with resets between streams.
#include "chunks.hpp"
#include "flydar/laser_gateway/response_parser.hpp"

namespace flydar::fuzz {

void rplidar_parser(Input data) {
  laser::ResponseParser parser;
  std::size_t chunks = 0;
  for_each_chunk(data, [&](Input chunk) {
    parser.feed(chunk);
    parser.responses().clear();
    parser.samples().clear();
    parser.gaps().clear();
    // Now and then the gateway reconnects (or sends STOP) mid-stream.
    if (++chunks % 97 == 0) parser.reset();
  });
  parser.flush();
}

}  // namespace flydar::fuzz
