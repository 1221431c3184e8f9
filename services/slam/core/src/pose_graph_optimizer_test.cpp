#include "flydar/slam/pose_graph_optimizer.hpp"

#include "flydar/slam/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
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

// A corridor of 40 nodes 0.2 m apart, chained by exact local matches, every node closed against the
// first submap with 2 cm of noise, and four neighbouring nodes closed 0.25 m off to the side (a
// wrong closure that scored well). With the shipped weights and Huber scale the wrong closures
// move the chain less than with the scale used before round 11 (50, quadratic up to 25 cm), and the
// chain's own relations stay within a few mm: loop closures must not bend the trajectory locally.
double worst_bend(double loop_huber_scale, double* worst_offset) {
  const SlamConfig config;
  constexpr int kNodes = 40;
  std::vector<Rigid2> truth, nodes;
  for (int i = 0; i < kNodes; ++i) truth.push_back({0.2 * i, 0.0, 0.0});
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<RelativeConstraint> c;
  for (int i = 1; i < kNodes; ++i) {
    c.push_back({RelativeConstraint::Kind::NodeNode, i - 1, i, truth[static_cast<std::size_t>(i - 1)].inverse() * truth[static_cast<std::size_t>(i)],
                 config.local_translation_weight, config.local_rotation_weight, 0.0});
  }
  for (int i = 0; i < kNodes; ++i) {
    Rigid2 z = truth[static_cast<std::size_t>(i)];
    z.x += noise(rng);
    z.y += noise(rng);
    if (i >= 20 && i < 24) z.y += 0.25;
    c.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, z, config.loop_translation_weight,
                 config.loop_rotation_weight, loop_huber_scale});
  }
  nodes = truth;
  std::vector<Rigid2> submaps = {Rigid2::identity()};
  optimize_pose_graph(submaps, nodes, c, 100);
  double bend = 0.0, offset = 0.0;
  for (int i = 0; i < kNodes; ++i) {
    offset = std::max(offset, std::abs(nodes[static_cast<std::size_t>(i)].y));
    if (i == 0) continue;
    const Rigid2 d = (nodes[static_cast<std::size_t>(i - 1)].inverse() * nodes[static_cast<std::size_t>(i)]) *
                     (truth[static_cast<std::size_t>(i - 1)].inverse() * truth[static_cast<std::size_t>(i)]).inverse();
    bend = std::max(bend, d.norm());
  }
  *worst_offset = offset;
  return bend;
}

TEST(PoseGraphOptimizer, ShippedHuberScaleKeepsAWrongLoopClosureFromBendingTheChain) {
  double offset_shipped = 0.0, offset_before = 0.0;
  const double bend_shipped = worst_bend(SlamConfig{}.loop_huber_scale, &offset_shipped);
  const double bend_before = worst_bend(50.0, &offset_before);
  std::printf("wrong closure 0.25 m off: chain moved %.4f m (scale %.0f) vs %.4f m (scale 50); worst relation %.4f vs %.4f m\n",
              offset_shipped, SlamConfig{}.loop_huber_scale, offset_before, bend_shipped, bend_before);
  EXPECT_LT(offset_shipped, 0.6 * offset_before);
  EXPECT_LT(bend_shipped, 0.6 * bend_before);
  EXPECT_LT(offset_shipped, 0.05);  // a fifth of the wrong closure's 0.25 m
}

// The end of a long loop held where the drift put it: 30 nodes 0.2 m apart, chained by exact local
// matches, each held 0.7 m off the truth with the node-in-submap weight and Huber scale (as the
// rest of a long loop's graph holds its end; here against the frame). Three agreeing closures of
// the wide search put the last nodes at the truth. Returns how far the end node stays from it.
double end_offset_against_the_drift(double wide_huber_scale) {
  const SlamConfig config;
  constexpr int kNodes = 30;
  const Rigid2 drift{0.0, 0.7, 0.0};
  std::vector<Rigid2> truth, nodes;
  for (int i = 0; i < kNodes; ++i) truth.push_back({0.2 * i, 0.0, 0.0});
  std::vector<Rigid2> submaps = {Rigid2::identity()};
  std::vector<RelativeConstraint> c;
  for (int i = 0; i < kNodes; ++i) {
    nodes.push_back(drift * truth[static_cast<std::size_t>(i)]);
    if (i > 0) {
      c.push_back({RelativeConstraint::Kind::NodeNode, i - 1, i,
                   truth[static_cast<std::size_t>(i - 1)].inverse() * truth[static_cast<std::size_t>(i)],
                   config.local_translation_weight, config.local_rotation_weight, 0.0});
    }
    c.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, nodes.back(),
                 config.intra_translation_weight, config.intra_rotation_weight, config.intra_huber_scale});
  }
  for (int i = kNodes - 3; i < kNodes; ++i) {
    c.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, truth[static_cast<std::size_t>(i)], config.loop_translation_weight,
                 config.loop_rotation_weight, wide_huber_scale});
  }
  optimize_pose_graph(submaps, nodes, c, 100);
  const double after = (truth.back().inverse() * nodes.back()).norm();
  std::printf("wide closures' Huber scale %.0f: the end %.3f m from the truth (the drift %.1f m)\n", wide_huber_scale,
              after, drift.norm());
  return after;
}

TEST(PoseGraphOptimizer, ConfirmedWideClosuresPullAgainstTheDrift) {
  const double shipped = end_offset_against_the_drift(SlamConfig{}.loop_wide_huber_scale);
  const double bounded = end_offset_against_the_drift(SlamConfig{}.loop_huber_scale);
  EXPECT_LT(shipped, 0.5 * bounded);
}

TEST(NormalisedSqrtInformation, ScalesFloorsAndRotatesIntoTheResidualFrame) {
  // A corridor along x: 100 times more information across it than along it.
  const std::array<double, 3> corridor{1.0, 0.0, 100.0};
  const auto l = normalised_sqrt_information(corridor, 0.0, 0.1);
  EXPECT_NEAR(l[0], std::sqrt(0.1), 1e-12);  // 0.01 of the largest, floored at 0.1
  EXPECT_NEAR(l[1], 0.0, 1e-12);
  EXPECT_NEAR(l[2], 1.0, 1e-12);
  // Seen from a frame turned 90 degrees, the weak direction is that frame's y.
  const auto turned = normalised_sqrt_information(corridor, M_PI / 2, 0.1);
  EXPECT_NEAR(turned[0], 1.0, 1e-12);
  EXPECT_NEAR(turned[1], 0.0, 1e-12);
  EXPECT_NEAR(turned[2], std::sqrt(0.1), 1e-12);
  // Above the floor the ratio is kept; scaling the information changes nothing.
  const auto kept = normalised_sqrt_information({25.0, 0.0, 100.0}, 0.0, 0.1);
  EXPECT_NEAR(kept[0], 0.5, 1e-12);
  const auto scaled = normalised_sqrt_information({2500.0, 0.0, 10000.0}, 0.0, 0.1);
  EXPECT_NEAR(scaled[0], 0.5, 1e-12);
  // 45 degrees: L^2 reproduces the normalised information with its off-diagonal term.
  const auto diag = normalised_sqrt_information({50.5, 49.5, 50.5}, 0.0, 0.01);  // eigenvalues 1 and 100
  EXPECT_NEAR(diag[0] * diag[0] + diag[1] * diag[1], 0.505, 1e-9);
  EXPECT_NEAR(diag[0] * diag[1] + diag[1] * diag[2], 0.495, 1e-9);
  // Nothing usable: isotropic.
  const std::array<double, 3> identity{1.0, 0.0, 1.0};
  EXPECT_EQ(normalised_sqrt_information({0.0, 0.0, 0.0}, 0.3, 0.1), identity);
  EXPECT_EQ(normalised_sqrt_information({NAN, 0.0, 1.0}, 0.3, 0.1), identity);
  EXPECT_EQ(normalised_sqrt_information(corridor, 0.3, 0.0), identity);  // off
  EXPECT_EQ(normalised_sqrt_information(corridor, 0.3, 1.0), identity);
}

// A corridor the local matching left short: 30 nodes 0.2 m apart along x, of which the ten in
// the middle were matched 0.14 m apart (a stall: 0.6 m short in all). Nodes 0-14 are in submap 0
// (held fixed), 15-29 in submap 1, each at its matched pose. Three closures of the last nodes
// against submap 0 know the truth. Returns how far the end stays short along the corridor, and
// (through `across`) how far it moves across it.
double stall_left_after_closures(double floor, double* across) {
  const SlamConfig config;
  constexpr int kNodes = 30;
  std::vector<Rigid2> truth, matched;
  double x = 0.0;
  for (int i = 0; i < kNodes; ++i) {
    truth.push_back({0.2 * i, 0.0, 0.0});
    if (i > 0) x += (i >= 10 && i < 20) ? 0.14 : 0.2;
    matched.push_back({x, 0.0, 0.0});
  }
  // The matches saw the walls (across) a hundred times better than the end wall (along).
  const std::array<double, 3> information{1.0, 0.0, 100.0};
  std::vector<Rigid2> submaps = {Rigid2::identity(), matched[15]};
  std::vector<Rigid2> nodes = matched;
  std::vector<RelativeConstraint> c;
  for (int i = 0; i < kNodes; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    RelativeConstraint local;
    if (i > 0) {
      local = {RelativeConstraint::Kind::NodeNode, i - 1, i, matched[u - 1].inverse() * matched[u],
               config.local_translation_weight, config.local_rotation_weight, 0.0};
      local.translation_sqrt_information = normalised_sqrt_information(information, matched[u - 1].theta, floor);
      c.push_back(local);
    }
    const int si = i < 15 ? 0 : 1;
    RelativeConstraint intra{RelativeConstraint::Kind::SubmapNode, si, i,
                             submaps[static_cast<std::size_t>(si)].inverse() * matched[u],
                             config.intra_translation_weight, config.intra_rotation_weight, config.intra_huber_scale};
    intra.translation_sqrt_information = normalised_sqrt_information(information, 0.0, floor);
    c.push_back(intra);
  }
  for (int i = kNodes - 3; i < kNodes; ++i) {
    c.push_back({RelativeConstraint::Kind::SubmapNode, 0, i, truth[static_cast<std::size_t>(i)],
                 config.loop_translation_weight, config.loop_rotation_weight, config.loop_huber_scale});
  }
  optimize_pose_graph(submaps, nodes, c, 100);
  const Rigid2 end = truth.back().inverse() * nodes.back();
  *across = std::abs(end.y);
  std::printf("local information floor %.2f: the end %.3f m short along the corridor (matched %.3f), %.4f m across\n",
              floor, -end.x, truth.back().x - matched.back().x, *across);
  return -end.x;
}

TEST(PoseGraphOptimizer, CorridorWeightedLocalConstraintsLetClosuresStretchAStall) {
  double across_shipped = 0.0, across_isotropic = 0.0;
  const double shipped = stall_left_after_closures(SlamConfig{}.local_information_floor, &across_shipped);
  const double isotropic = stall_left_after_closures(0.0, &across_isotropic);
  ASSERT_GT(SlamConfig{}.local_information_floor, 0.0);
  EXPECT_GT(isotropic, 0.15);  // of the 0.6 m: 0.21 here
  EXPECT_LT(shipped, 0.25 * isotropic);  // 0.004 m here
  EXPECT_LT(across_shipped, 1e-6);
  EXPECT_LT(across_isotropic, 1e-6);
}

}  // namespace
}  // namespace flydar::slam
