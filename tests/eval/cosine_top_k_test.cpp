#include "eval/cosine_top_k.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace zsm {
namespace {

TEST(CosineTopK, FindsTheMostSimilarRowsBestFirstWhateverTheirLength) {
  Array2D<float> rows(5, 3);
  const std::vector<std::vector<float>> v = {{1, 0, 0}, {0, 10, 0}, {3, 3, 0}, {-1, 0, 0}, {0, 0, 0}};
  for (std::size_t r = 0; r < v.size(); ++r)
    for (std::size_t c = 0; c < 3; ++c) rows.at(r, c) = v[r][c];
  normalize_rows(rows);
  const auto top = cosine_top_k(rows, {2, 0.1f, 0}, 3);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].row, 0u);
  EXPECT_EQ(top[1].row, 2u);
  EXPECT_EQ(top[2].row, 1u);
  EXPECT_NEAR(top[1].score, cosine_similarity({3, 3, 0}, {2, 0.1f, 0}), 1e-6);
  EXPECT_EQ(cosine_top_k(rows, {1, 0, 0}, 10).size(), 5u);
  EXPECT_EQ(cosine_top_k(rows, {1, 0, 0}, 10).back().row, 3u);  // opposite direction: last
  EXPECT_THROW(cosine_top_k(rows, {1, 0}, 1), std::exception);
}

// Rows and queries of values near 1e-42 (a norm whose inverse is past float's range) have a
// direction all the same: unit rows, finite scores, the ranking of the same vectors at a usual size.
TEST(CosineTopK, VectorsOfTinyValuesKeepTheirDirection) {
  Array2D<float> rows(2, 3), tiny(2, 3);
  const std::vector<std::vector<float>> v = {{1, 2, 0}, {0, 1, 3}};
  for (std::size_t r = 0; r < 2; ++r)
    for (std::size_t c = 0; c < 3; ++c) {
      rows.at(r, c) = v[r][c];
      tiny.at(r, c) = v[r][c] * 1e-42f;
    }
  normalize_rows(rows);
  normalize_rows(tiny);
  for (std::size_t i = 0; i < rows.values.size(); ++i) EXPECT_NEAR(tiny.values[i], rows.values[i], 2e-3) << i;
  const auto usual = cosine_top_k(rows, {0, 1, 2}, 2), small = cosine_top_k(rows, {0, 1e-42f, 2e-42f}, 2);
  ASSERT_EQ(small.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(small[i].row, usual[i].row);
    EXPECT_TRUE(std::isfinite(small[i].score));
    EXPECT_NEAR(small[i].score, usual[i].score, 2e-3);
  }
}

TEST(CosineTopK, AgreesWithABruteForceScan) {
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0, 1);
  Array2D<float> rows(500, 16);
  for (auto& x : rows.values) x = g(rng);
  const Array2D<float> raw = rows;
  normalize_rows(rows);
  std::vector<float> q(16);
  for (auto& x : q) x = g(rng);
  const auto top = cosine_top_k(rows, q, 10);
  std::vector<std::pair<float, std::size_t>> all;
  for (std::size_t r = 0; r < raw.rows; ++r)
    all.push_back({-cosine_similarity(std::vector<float>(raw.row(r), raw.row(r) + 16), q), r});
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(top[i].row, all[i].second) << i;
    EXPECT_NEAR(top[i].score, -all[i].first, 1e-5);
  }
}

}  // namespace
}  // namespace zsm
