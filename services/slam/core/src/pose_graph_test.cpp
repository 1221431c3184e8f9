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

TEST(WideSearchEstimate, FromTheSubmapsLastNodeAndTheOdometrySinceWhenBothHaveIt) {
  // The graph's estimate of the node has turned 30 deg away over a long loop; the odometry has not.
  const Rigid2 submap{10.0, 5.0, 0.5};
  const Rigid2 last{12.0, 6.0, 0.6};  // the submap's last node
  const Rigid2 odometry_last{100.0, 50.0, -1.0};
  const Rigid2 odometry_since{40.0, -3.0, 2.0};  // 840 m later it would be more; the geometry is the same
  const Rigid2 odometry_now = odometry_last * odometry_since;
  const Rigid2 truth = last * odometry_since;
  const Rigid2 drifted = truth * Rigid2{3.0, -2.0, 0.52};
  const Rigid2 from_odometry = wide_search_estimate(submap, last, odometry_last, drifted, odometry_now, true);
  const Rigid2 expected = submap.inverse() * truth;
  EXPECT_NEAR(from_odometry.x, expected.x, 1e-9);
  EXPECT_NEAR(from_odometry.y, expected.y, 1e-9);
  EXPECT_NEAR(from_odometry.theta, expected.theta, 1e-9);
  // Off, or without odometry at either node: the graph's estimate.
  const Rigid2 graph = submap.inverse() * drifted;
  for (const Rigid2& e : {wide_search_estimate(submap, last, odometry_last, drifted, odometry_now, false),
                          wide_search_estimate(submap, last, std::nullopt, drifted, odometry_now, true),
                          wide_search_estimate(submap, last, odometry_last, drifted, std::nullopt, true)}) {
    EXPECT_NEAR(e.x, graph.x, 1e-9);
    EXPECT_NEAR(e.y, graph.y, 1e-9);
    EXPECT_NEAR(e.theta, graph.theta, 1e-9);
  }
  EXPECT_GT((from_odometry.inverse() * graph).norm(), 3.0);
}

TEST(WideSearchDue, OpensSoonerForANodeWithOdometry) {
  const SlamConfig c;
  ASSERT_LT(c.loop_wide_open_nodes_odometry, c.loop_wide_open_nodes);
  const int last = 1000;  // the last loop closure
  const int every = c.loop_wide_every_n_nodes;
  const auto first_due = [&](const SlamConfig& config, bool odometry) {
    for (int i = last; i < last + 10000; ++i)
      if (wide_search_due(config, i, last, odometry)) return i - last;
    return -1;
  };
  // The first node due is the first multiple of loop_wide_every_n_nodes at least that many nodes on.
  const auto expected = [&](int open) { return ((last + open + every - 1) / every) * every - last; };
  EXPECT_EQ(first_due(c, true), expected(c.loop_wide_open_nodes_odometry));
  EXPECT_EQ(first_due(c, false), expected(c.loop_wide_open_nodes));
  // Only every loop_wide_every_n_nodes-th node.
  const int due = last + expected(c.loop_wide_open_nodes_odometry);
  EXPECT_TRUE(wide_search_due(c, due + every, last, true));
  EXPECT_FALSE(wide_search_due(c, due + 1, last, true));
  // Without loop_wide_from_odometry a node with odometry is located by the graph: the plain count.
  SlamConfig graph_located = c;
  graph_located.loop_wide_from_odometry = false;
  EXPECT_EQ(first_due(graph_located, true), expected(c.loop_wide_open_nodes));
  // Window 0: off.
  SlamConfig off = c;
  off.loop_wide_window_m = 0.0;
  EXPECT_EQ(first_due(off, true), -1);
  EXPECT_EQ(first_due(off, false), -1);
}

}  // namespace
}  // namespace flydar::slam
