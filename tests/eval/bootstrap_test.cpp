#include "eval/bootstrap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "eval/distance_share.h"

namespace zsm {
namespace {

TEST(Bootstrap, SameSeedSameResamplesAndIndicesInRange) {
  const BootstrapResamples a(7, 50, 42), b(7, 50, 42), c(7, 50, 43);
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_NE(a.samples(), c.samples());
  ASSERT_EQ(a.samples().size(), 50u);
  for (const auto& s : a.samples()) {
    ASSERT_EQ(s.size(), 7u);
    for (auto i : s) EXPECT_LT(i, 7u);
  }
}

TEST(Bootstrap, ConstantValuesHaveAPointInterval) {
  const Estimate e = bootstrap_mean({2.5, 2.5, 2.5, 2.5}, 200, 1);
  EXPECT_DOUBLE_EQ(e.value, 2.5);
  EXPECT_DOUBLE_EQ(e.low, 2.5);
  EXPECT_DOUBLE_EQ(e.high, 2.5);
  EXPECT_EQ(e.n, 4u);
}

TEST(Bootstrap, IntervalHoldsTheMeanAndLiesInsideTheDataRange) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const Estimate e = bootstrap_mean(v, 2000, 7);
  EXPECT_DOUBLE_EQ(e.value, 5.5);
  EXPECT_LT(e.low, 5.5);
  EXPECT_GT(e.high, 5.5);
  EXPECT_GE(e.low, 1.0);
  EXPECT_LE(e.high, 10.0);
  // The standard error of the mean is 0.91: a 95 % interval is about +-1.8 wide; allow slack.
  EXPECT_GT(e.high - e.low, 2.0);
  EXPECT_LT(e.high - e.low, 5.0);
}

TEST(Bootstrap, NaNValuesAreDroppedAndNothingGivesAnEmptyEstimate) {
  const Estimate e = bootstrap_mean({1, std::nan(""), 3}, 100, 1);
  EXPECT_EQ(e.n, 2u);
  EXPECT_DOUBLE_EQ(e.value, 2.0);
  const Estimate none = bootstrap_mean({}, 100, 1);
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.value));
}

TEST(Bootstrap, QuantilesInterpolateLikeNumpy) {
  const std::vector<double> s = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(sorted_quantile(s, 0.0), 1);
  EXPECT_DOUBLE_EQ(sorted_quantile(s, 1.0), 4);
  EXPECT_DOUBLE_EQ(sorted_quantile(s, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(sorted_quantile(s, 0.025), 1.075);
}

TEST(DistanceShare, ShareOfTheSummedAverageDistances) {
  // Pair distances: source |10-0|, |6-2| -> mean 7; model |1-0|, |5-2| -> mean 2. share 2 / 9.
  const std::vector<double> target = {0, 2}, source = {10, 6}, model = {1, 5};
  const BootstrapResamples r(2, 100, 3);
  const DistanceShare d = distance_share(model, source, target, r);
  EXPECT_DOUBLE_EQ(d.source_distance.value, 7.0);
  EXPECT_DOUBLE_EQ(d.distance.value, 2.0);
  EXPECT_DOUBLE_EQ(d.share.value, 2.0 / 9.0);
  EXPECT_EQ(d.share.n, 2u);
  // Every resample is {0,0}, {0,1}, {1,0} or {1,1}: shares 1/11, 2/9, 2/9, 3/7.
  EXPECT_GE(d.share.low, 1.0 / 11 - 1e-12);
  EXPECT_LE(d.share.high, 3.0 / 7 + 1e-12);
  EXPECT_TRUE(std::isnan(distance_share(0.0, 0.0)));
  EXPECT_DOUBLE_EQ(distance_share(1.0, 3.0), 0.25);
}

TEST(DistanceShare, LengthsMustAgree) {
  const BootstrapResamples r(2, 10, 3);
  EXPECT_THROW(distance_share({1, 2}, {1}, {1, 2}, r), Error);
  EXPECT_THROW(distance_share({1, 2, 3}, {1, 2, 3}, {1, 2, 3}, r), Error);
}

}  // namespace
}  // namespace zsm
