#include "eval/pca.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zsm {
namespace {

// Points spread 10 along u, 3 along v and 0.1 along the other axes of R^6, around a known mean:
// the principal axes must be u then v, the variances 100 and 9 (to sampling error).
TEST(Pca, FindsKnownPrincipalAxesAndVariances) {
  const std::size_t d = 6, n = 4000;
  std::vector<double> u = {1, 1, 0, 0, 0, 0}, v = {0, 0, 1, -1, 1, 0};
  const double nu = std::sqrt(2.0), nv = std::sqrt(3.0);
  for (auto& x : u) x /= nu;
  for (auto& x : v) x /= nv;
  const std::vector<double> mean = {5, -2, 1, 0, 3, 7};
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  Array2D<float> rows(n, d);
  std::vector<double> a_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 10 * g(rng), b = 3 * g(rng);
    a_of[i] = a;
    for (std::size_t c = 0; c < d; ++c) rows.at(i, c) = static_cast<float>(mean[c] + a * u[c] + b * v[c] + 0.1 * g(rng));
  }
  const PcaResult p = pca(rows, 2);
  for (std::size_t c = 0; c < d; ++c) EXPECT_NEAR(p.mean[c], mean[c], 0.5);
  double dot_u = 0, dot_v = 0, dot_uv = 0;
  for (std::size_t c = 0; c < d; ++c) {
    dot_u += p.axes.at(0, c) * u[c];
    dot_v += p.axes.at(1, c) * v[c];
    dot_uv += p.axes.at(0, c) * p.axes.at(1, c);
  }
  EXPECT_GT(std::abs(dot_u), 0.999);
  EXPECT_GT(std::abs(dot_v), 0.999);
  EXPECT_NEAR(dot_uv, 0, 1e-5);
  EXPECT_NEAR(p.variances[0], 100, 8);
  EXPECT_NEAR(p.variances[1], 9, 0.8);
  // Sign convention: the largest entry of each axis is positive.
  EXPECT_GT(p.axes.at(0, 0) + p.axes.at(0, 1), 0);
  // Projections on the first axis are the latent coordinate (up to the sign, to the noise).
  const double sign = dot_u > 0 ? 1 : -1;
  for (std::size_t i = 0; i < 20; ++i) EXPECT_NEAR(p.projections.at(i, 0), sign * a_of[i], 0.5) << i;
}

TEST(Pca, DegenerateInputs) {
  Array2D<float> one(1, 3, 2.f);
  const PcaResult p = pca(one, 2);
  EXPECT_EQ(p.projections.rows, 1u);
  EXPECT_EQ(p.projections.at(0, 0), 0.f);
  Array2D<float> same(5, 3, 1.f);  // no variance at all
  const PcaResult q = pca(same, 2);
  EXPECT_EQ(q.variances[0], 0.0);
  EXPECT_THROW(pca(same, 4), std::exception);
}

}  // namespace
}  // namespace zsm
