// The pose graph's verification of wide loop-closure candidates (loop_wide_*, config.hpp).
#include "flydar/slam/pose_graph.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flydar::slam {
namespace {

TEST(WideLoopCandidates, AgreeOnlyOnTheSameSubmapFromOtherNodesWithinTheTolerance) {
  // A long loop's drift (26 m, 4 deg) seen by three nodes: their corrections agree to a few cm.
  // False matches at that range score as high, but land at offsets that differ from node to node.
  const Rigid2 drift{-18.6, -18.1, 0.07};
  const auto candidate = [](int node, int submap, const Rigid2& correction) {
    WideLoopCandidate c;
    c.node = node;
    c.submap = submap;
    c.correction = correction;
    return c;
  };
  const std::vector<WideLoopCandidate> pool = {
      candidate(5900, 27, drift * Rigid2{0.10, -0.05, 0.004}),  // agrees
      candidate(5910, 27, drift * Rigid2{17.0, 5.0, -0.2}),     // a false match, same submap
      candidate(5910, 26, drift),                                // another submap
      candidate(5920, 27, drift * Rigid2{-0.2, 0.3, -0.01}),    // agrees
      candidate(5930, 27, drift),                                // the same node
      candidate(5925, 27, drift * Rigid2{0.0, 0.0, 0.05}),      // 2.9 deg off
  };
  const WideLoopCandidate now = candidate(5930, 27, drift);
  EXPECT_EQ(agreeing_candidates(pool, now, 0.5, 0.035), (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(agreeing_candidates(pool, now, 0.5, 0.06), (std::vector<std::size_t>{0, 3, 5}));
  EXPECT_EQ(agreeing_candidates(pool, now, 0.1, 0.035), (std::vector<std::size_t>{}));
  EXPECT_TRUE(agreeing_candidates({}, now, 0.5, 0.035).empty());
}

}  // namespace
}  // namespace flydar::slam
