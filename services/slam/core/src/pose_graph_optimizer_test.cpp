#include "flydar/slam/pose_graph_optimizer.hpp"

#include <gtest/gtest.h>

#include <random>

namespace flydar::slam {
namespace {

// A square loop driven twice: nodes on its corners, one submap at the start. Odometry is biased
// (it turns 3 degrees too little per corner); loop closures to the submap know the truth. The
// optimum has the nodes back on the square.
TEST(PoseGraphOptimizer, RecoversAKnownSolution) {
  std::vector<Rigid2> truth;
  for (int lap = 0; lap < 2; ++lap) {
    for (int k = 0; k < 4; ++k) {
      const double a = k * M_PI / 2;
      const double corners[4][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
      truth.push_back({corners[k][0], corners[k][1], normalize_angle(a)});
    }
  }
  std::vector<RelativeConstraint> constraints;
  std::vector<Rigid2> nodes = {truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Rigid2 odo = truth[i - 1].inverse() * truth[i];
    odo.theta -= 0.05;
    nodes.push_back(nodes.back() * odo);
    constraints.push_back({RelativeConstraint::Kind::NodeNode, static_cast<int>(i - 1), static_cast<int>(i), odo, 10, 10, 0});
  }
  std::vector<Rigid2> submaps = {truth[0]};
  for (int i : {0, 3, 4, 7}) {
    constraints.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, truth[0].inverse() * truth[static_cast<std::size_t>(i)],
                           1000, 1000, 1.0});
  }
  const auto summary = optimize_pose_graph(submaps, nodes, constraints, 100);
  EXPECT_TRUE(summary.converged);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(nodes[i].x, truth[i].x, 0.3) << i;
    EXPECT_NEAR(nodes[i].y, truth[i].y, 0.3) << i;
    EXPECT_NEAR(normalize_angle(nodes[i].theta - truth[i].theta), 0.0, 0.05) << i;
  }
  EXPECT_DOUBLE_EQ(submaps[0].x, truth[0].x);  // held fixed
}

TEST(PoseGraphOptimizer, ExactConstraintsGiveTheExactPoses) {
  std::vector<Rigid2> truth = {{0, 0, 0}, {1, 0.5, 0.3}, {2, 1.5, 1.2}, {1.5, 3, 2.8}};
  std::vector<Rigid2> nodes(truth.size(), Rigid2{0.5, 0.5, 0.1});
  std::vector<Rigid2> submaps = {{0.2, -0.1, 0.05}};
  std::vector<RelativeConstraint> c;
  for (int i = 0; i < 4; ++i) {
    c.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, submaps[0].inverse() * truth[static_cast<std::size_t>(i)], 100, 100, 0});
  }
  optimize_pose_graph(submaps, nodes, c, 50);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(nodes[i].x, truth[i].x, 1e-6);
    EXPECT_NEAR(nodes[i].y, truth[i].y, 1e-6);
    EXPECT_NEAR(nodes[i].theta, truth[i].theta, 1e-6);
  }
}

}  // namespace
}  // namespace flydar::slam
