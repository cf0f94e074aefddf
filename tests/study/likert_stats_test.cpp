// The study's statistics against values computed independently (mpmath, 30 digits).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "study/likert_stats.h"

namespace zsm {
namespace {

TEST(LikertStats, IncompleteBetaAndStudentTMatchReferenceValues) {
  EXPECT_NEAR(regularized_incomplete_beta(2, 3, 0.4), 0.5248, 1e-12);
  EXPECT_NEAR(student_t_cdf(-1.5, 2.5), 0.12391822654314813, 1e-10);
  EXPECT_NEAR(student_t_cdf(0, 7), 0.5, 1e-15);
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174705, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451051977943, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2621571627982055, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0422724563012383, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.2621571627982055, 1e-9);
}

TEST(LikertStats, MeanIntervalIsTheStudentTInterval) {
  const MeanInterval r = mean_interval({3, 4, 5, 4, 4});
  EXPECT_EQ(r.n, 5u);
  EXPECT_DOUBLE_EQ(r.mean, 4.0);
  EXPECT_NEAR(r.sd, 0.7071067811865476, 1e-12);
  EXPECT_NEAR(r.low, 3.122010966914917, 1e-9);
  EXPECT_NEAR(r.high, 4.877989033085083, 1e-9);
  EXPECT_THROW(mean_interval({1, 2}, 1.0), std::invalid_argument);
}

TEST(LikertStats, OneSampleAndPairedTTestsMatchReferenceValues) {
  const TTest one = one_sample_t_test({1, 2, 3, 4, 5}, 0);
  EXPECT_NEAR(one.t, 4.242640687119285, 1e-12);
  EXPECT_DOUBLE_EQ(one.df, 4);
  EXPECT_NEAR(one.p, 0.013235599563682692, 1e-10);
  const TTest paired = paired_t_test({4, 5, 3, 4, 5, 4}, {3, 3, 3, 4, 2, 3});
  EXPECT_EQ(paired.n, 6u);
  EXPECT_NEAR(paired.mean_difference, 7.0 / 6.0, 1e-12);
  EXPECT_NEAR(paired.t, 2.444506035193525, 1e-12);
  EXPECT_NEAR(paired.p, 0.05832930280626264, 1e-10);
  // Swapping the samples flips t, keeps p.
  const TTest swapped = paired_t_test({3, 3, 3, 4, 2, 3}, {4, 5, 3, 4, 5, 4});
  EXPECT_NEAR(swapped.t, -paired.t, 1e-12);
  EXPECT_NEAR(swapped.p, paired.p, 1e-12);
  EXPECT_THROW(paired_t_test({1, 2}, {1}), std::invalid_argument);
}

TEST(LikertStats, DegenerateSamplesGiveDefinedResults) {
  // All values the same: no spread, so no interval and no test (t would be x / 0 or 0 / 0).
  const TTest constant = one_sample_t_test({4, 4, 4}, 3);
  EXPECT_DOUBLE_EQ(constant.mean_difference, 1);
  EXPECT_DOUBLE_EQ(constant.df, 2);
  EXPECT_TRUE(std::isnan(constant.t) && std::isnan(constant.p));
  const TTest equal = paired_t_test({2, 3, 4}, {2, 3, 4});
  EXPECT_TRUE(std::isnan(equal.t) && std::isnan(equal.p));
  const MeanInterval flat = mean_interval({4, 4});
  EXPECT_DOUBLE_EQ(flat.sd, 0);
  EXPECT_TRUE(std::isnan(flat.low) && std::isnan(flat.high));
  // Equal but for rounding (4/3 computed two ways, a last bit apart) is no spread either; paired
  // samples whose differences are all 1 but for rounding give no test.
  const double third = 4.0 / 3, other = std::nextafter(third, 2.0);
  ASSERT_NE(third, other);
  EXPECT_TRUE(std::isnan(mean_interval({third, other, third}).low));
  EXPECT_TRUE(std::isnan(one_sample_t_test({third, other, third}, 1).p));
  EXPECT_TRUE(std::isnan(paired_t_test({13.0 / 3, 11.0 / 3}, {10.0 / 3, 8.0 / 3}).p));
  // Too few values for a figure: NaN, not a number that looks like a result.
  const TTest one = one_sample_t_test({5}, 3);
  EXPECT_DOUBLE_EQ(one.mean_difference, 2);
  EXPECT_TRUE(std::isnan(one.t) && std::isnan(one.df) && std::isnan(one.p));
  EXPECT_TRUE(std::isnan(one_sample_t_test({}, 3).mean_difference));
  const MeanInterval single = mean_interval({4});
  EXPECT_DOUBLE_EQ(single.mean, 4);
  EXPECT_TRUE(std::isnan(single.sd) && std::isnan(single.low) && std::isnan(single.high));
  const MeanInterval none = mean_interval({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.low));
}

TEST(LikertStats, HolmAdjustmentIsStepDownAndMonotone) {
  // Sorted 0.01, 0.02, 0.03, 0.5 -> 4*0.01, 3*0.02, max(0.06, 2*0.03), max(.., 0.5).
  const auto adjusted = holm_adjust({0.03, 0.5, 0.01, 0.02});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[2], 0.04, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[0], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(holm_adjust({0.6, 0.7})[0], 1.0);  // 2 * 0.6, capped at 1
  // A test that could not run (NaN) stays NaN and is not in the family: 2 * 0.01, max(0.02, 0.02).
  const double nan = std::nan("");
  const auto partial = holm_adjust({0.02, nan, 0.01, nan});
  EXPECT_NEAR(partial[2], 0.02, 1e-15);
  EXPECT_NEAR(partial[0], 0.02, 1e-15);
  EXPECT_TRUE(std::isnan(partial[1]) && std::isnan(partial[3]));
}

}  // namespace
}  // namespace zsm
