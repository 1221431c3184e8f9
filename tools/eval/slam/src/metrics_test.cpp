#include "flydar/eval/slam/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace flydar::eval::slam {
namespace {

std::vector<StampedPose2> straight_line(int n) {
  std::vector<StampedPose2> t;
  for (int i = 0; i < n; ++i) t.push_back({1'000'000'000LL * (i + 1), Rigid2{0.5 * i, 0.0, 0.0}});
  return t;
}

TEST(RelationMetric, ZeroForAPerfectTrajectoryInAnyFrame) {
  auto t = straight_line(10);
  std::vector<Relation> rel;
  for (int i = 0; i + 3 < 10; ++i) rel.push_back({t[i].stamp_ns, t[i + 3].stamp_ns, Rigid2{1.5, 0.0, 0.0}});
  const Rigid2 frame{3.0, -2.0, 1.0};  // the metric is frame-independent
  for (auto& p : t) p.pose = frame * p.pose;
  const auto m = relation_metric(t, rel);
  EXPECT_EQ(m.relations, 7u);
  EXPECT_NEAR(m.translation_m.mean, 0.0, 1e-9);
  EXPECT_NEAR(m.rotation_deg.mean, 0.0, 1e-9);
}

TEST(RelationMetric, KnownErrorsMeanAndSampleStd) {
  const auto t = straight_line(3);
  // References off by 0.1 m and 0.3 m in translation, 1 and 3 degrees in rotation.
  std::vector<Relation> rel = {{t[0].stamp_ns, t[1].stamp_ns, Rigid2{0.4, 0.0, 0.0}},
                               {t[1].stamp_ns, t[2].stamp_ns, Rigid2{0.5, 0.3, 0.0}},
                               {t[0].stamp_ns, t[2].stamp_ns + 400'000, Rigid2{1.0, 0.0, 1.0 * M_PI / 180}},
                               {t[0].stamp_ns, t[2].stamp_ns, Rigid2{1.0, 0.0, -3.0 * M_PI / 180}},
                               {t[0].stamp_ns, t[2].stamp_ns + 5'000'000, Rigid2{}}};  // 5 ms off: missing
  const auto m = relation_metric(t, rel);
  EXPECT_EQ(m.relations, 4u);
  EXPECT_EQ(m.missing, 1u);
  // Translation errors: 0.1, 0.3, and |R(-1 deg) * 0|... both rotated references end at (1, 0): 0.
  const double e3 = 0.0, e4 = 0.0;
  const double mean = (0.1 + 0.3 + e3 + e4) / 4.0;
  EXPECT_NEAR(m.translation_m.mean, mean, 1e-9);
  const double var = ((0.1 - mean) * (0.1 - mean) + (0.3 - mean) * (0.3 - mean) + 2 * mean * mean) / 3.0;
  EXPECT_NEAR(m.translation_m.std, std::sqrt(var), 1e-9);
  EXPECT_NEAR(m.rotation_deg.mean, 1.0, 1e-9);  // (0 + 0 + 1 + 3) / 4
  EXPECT_NEAR(m.rotation2_deg2.mean, 2.5, 1e-9);  // (0 + 0 + 1 + 9) / 4
}

TEST(Ate, ZeroAfterAlignmentAndKnownOtherwise) {
  auto truth = straight_line(20);
  for (std::size_t i = 0; i < truth.size(); ++i) truth[i].pose.y = std::sin(0.3 * static_cast<double>(i));
  auto est = truth;
  const Rigid2 frame{1.0, 2.0, 0.7};
  for (auto& p : est) p.pose = frame * p.pose;
  auto r = absolute_trajectory_error(est, truth);
  EXPECT_EQ(r.matched, 20u);
  EXPECT_NEAR(r.rms_m, 0.0, 1e-9);
  // A constant lateral offset of half the points by 0.2 m: RMS after alignment is below 0.1.
  for (std::size_t i = 0; i < est.size(); i += 2) est[i].pose = est[i].pose * Rigid2{0.0, 0.2, 0.0};
  r = absolute_trajectory_error(est, truth);
  EXPECT_GT(r.rms_m, 0.05);
  EXPECT_LE(r.rms_m, 0.1 + 1e-9);
}

TEST(RelationErrors, BinnedByTheTimesOfTheirStampsLargestFirst) {
  // A straight line at 0.5 m/s; the pose at 9 s is off by 0.4 m sideways. Relations 1 s apart
  // touching it carry 0.4 m each; the one from 1 s to 9 s too.
  auto t = straight_line(10);  // stamps 1 .. 10 s
  t[8].pose = t[8].pose * Rigid2{0.0, 0.4, 0.0};
  std::vector<Relation> rel;
  for (int i = 0; i + 1 < 10; ++i) rel.push_back({t[i].stamp_ns, t[i + 1].stamp_ns, Rigid2{0.5, 0.0, 0.0}});
  rel.push_back({t[0].stamp_ns, t[8].stamp_ns, Rigid2{4.0, 0.0, 0.0}});
  rel.push_back({t[0].stamp_ns, t[9].stamp_ns + 5'000'000, Rigid2{}});  // no pose within 1 ms
  std::size_t missing = 0;
  const auto errors = relation_errors(t, rel, 1'000'000, &missing);
  ASSERT_EQ(errors.size(), 10u);
  EXPECT_EQ(missing, 1u);
  EXPECT_NEAR(errors[7].translation_m, 0.4, 1e-9);  // 8 s -> 9 s
  EXPECT_NEAR(errors[8].translation_m, 0.4, 1e-9);  // 9 s -> 10 s
  EXPECT_NEAR(errors[9].translation_m, 0.4, 1e-9);  // 1 s -> 9 s
  EXPECT_NEAR(errors[0].translation_m, 0.0, 1e-9);
  // The metric is the mean of the same errors.
  EXPECT_NEAR(relation_metric(t, rel).translation_m.mean, 1.2 / 10.0, 1e-9);
  // Bins of 5 s from the first pose (1 s): [0, 5) holds 1..5 s, [5, 10) holds 6..10 s.
  const auto bins = relation_errors_by_time(errors, t[0].stamp_ns, 5.0);
  ASSERT_EQ(bins.size(), 3u);  // (0, 0), (0, 5), (5, 5)
  EXPECT_DOUBLE_EQ(bins[0].t1_s, 5.0);
  EXPECT_DOUBLE_EQ(bins[0].t2_s, 5.0);
  EXPECT_EQ(bins[0].relations, 4u);
  EXPECT_NEAR(bins[0].translation_sum_m, 0.8, 1e-9);
  EXPECT_DOUBLE_EQ(bins[1].t1_s, 0.0);
  EXPECT_DOUBLE_EQ(bins[1].t2_s, 5.0);
  EXPECT_NEAR(bins[1].translation_sum_m, 0.4, 1e-9);
  EXPECT_NEAR(bins[1].translation_max_m, 0.4, 1e-9);
  EXPECT_NEAR(bins[2].translation_sum_m, 0.0, 1e-9);
  EXPECT_THROW(relation_errors_by_time(errors, 0, 0.0), std::invalid_argument);
}

TEST(Relations, ReadsTheBenchmarkFormatAndNamesBadLines) {
  const auto path = (std::filesystem::temp_directory_path() / "flydar_rel_test.relations").string();
  std::ofstream(path) << "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 -1.682210\n";
  const auto rel = read_relations(path);
  ASSERT_EQ(rel.size(), 1u);
  EXPECT_EQ(rel[0].t1_ns, 976052905167303000LL);
  EXPECT_DOUBLE_EQ(rel[0].delta.theta, -1.682210);
  std::ofstream(path) << "1 2 3\n";
  EXPECT_THROW(read_relations(path), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace flydar::eval::slam
