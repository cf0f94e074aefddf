#include "eval/frechet_distance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace zsm {
namespace {

Array2D<double> rows(std::size_t cols, const std::vector<double>& v) {
  Array2D<double> a(v.size() / cols, cols);
  a.values = v;
  return a;
}

TEST(FrechetDistance, IdenticalSamplesAreAtZero) {
  const auto a = rows(2, {0, 0, 1, 2, 3, 1, -1, 4, 2, 2});
  EXPECT_NEAR(frechet_distance(a, a), 0.0, 1e-9);
}

TEST(FrechetDistance, ShiftedSamplesAreAtTheSquaredShift) {
  // Same covariance, means 3 and 4 apart: d^2 = 9 + 16.
  const auto a = rows(2, {0, 0, 1, 2, 3, 1, -1, 4, 2, 2});
  auto b = a;
  for (std::size_t r = 0; r < b.rows; ++r) b.at(r, 0) += 3, b.at(r, 1) += 4;
  EXPECT_NEAR(frechet_distance(a, b), 25.0, 1e-9);
}

TEST(FrechetDistance, OneDimensionalGaussiansGiveTheClosedForm) {
  // 1-D: d^2 = (m1 - m2)^2 + (s1 - s2)^2. {0, 2}: mean 1, var 2; {0, 6}: mean 3, var 18.
  const auto a = rows(1, {0, 2});
  const auto b = rows(1, {0, 6});
  EXPECT_NEAR(frechet_distance(a, b), 4.0 + std::pow(std::sqrt(2.0) - std::sqrt(18.0), 2), 1e-9);
}

TEST(FrechetDistance, DiagonalCovariancesFromMeansAndCovariances) {
  // C1 = diag(1, 4), C2 = diag(9, 1): tr = 1 + 4 + 9 + 1 - 2 (3 + 2) = 5; means equal.
  Array2D<double> c1(2, 2, 0.0), c2(2, 2, 0.0);
  c1.at(0, 0) = 1, c1.at(1, 1) = 4, c2.at(0, 0) = 9, c2.at(1, 1) = 1;
  EXPECT_NEAR(frechet_distance({1, 1}, c1, {1, 1}, c2), 5.0, 1e-9);
  // Non-commuting: C1 = [[2,1],[1,2]], C2 = I: sqrt(C1) has trace sqrt(3) + 1.
  Array2D<double> c3(2, 2, 1.0), id(2, 2, 0.0);
  c3.at(0, 0) = c3.at(1, 1) = 2;
  id.at(0, 0) = id.at(1, 1) = 1;
  EXPECT_NEAR(frechet_distance({0, 0}, c3, {0, 0}, id), 4 + 2 - 2 * (std::sqrt(3.0) + 1), 1e-9);
}

TEST(FrechetDistance, MomentsMergeAsPooledSamples) {
  const auto a = rows(2, {0, 0, 1, 2, 3, 1});
  const auto b = rows(2, {-1, 4, 2, 2});
  GaussianMoments m = row_moments(a);
  m.merge(row_moments(b));
  const auto pooled = row_moments(rows(2, {0, 0, 1, 2, 3, 1, -1, 4, 2, 2}));
  EXPECT_EQ(m.count, 5u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(m.covariance().values[i], pooled.covariance().values[i], 1e-12);
  // Unbiased covariance of x = {0, 1, 3, -1, 2}: mean 1, sum of squares 10, / 4.
  EXPECT_NEAR(pooled.covariance().at(0, 0), 2.5, 1e-12);
  EXPECT_THROW(m.merge(GaussianMoments(3)), Error);
}

TEST(FrechetDistance, ColumnsChooseTheCoordinatesAndFewSamplesGiveNaN) {
  const auto a = rows(3, {0, 0, 100, 1, 1, -50, 2, 0, 7});
  auto b = a;
  for (std::size_t r = 0; r < b.rows; ++r) b.at(r, 2) += 1000;
  EXPECT_NEAR(frechet_distance(a, b, {0, 1}), 0.0, 1e-9);
  EXPECT_NEAR(frechet_distance(a, b, {2}), 1e6, 1e-3);
  EXPECT_TRUE(std::isnan(frechet_distance(rows(2, {1, 2}), rows(2, {1, 2, 3, 4}))));  // 1 sample
}

}  // namespace
}  // namespace zsm
