#include "eval/cosine_top_k.h"

#include <cblas.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace zsm {

namespace {

// cblas sizes are int in Debian's cblas.h (netlib's CBLAS_INT) and OpenBLAS's own (blasint).
int blas_int(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("matrix of " + std::to_string(n) + " rows or columns: too large for BLAS");
  return static_cast<int>(n);
}

// Scales n floats to unit length. A vector shorter than about 3e-39 (values near 1e-42) has an
// inverse norm past float's range: scaled in double then, not multiplied by an infinity.
void scale_to_unit(float* p, std::size_t n) {
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) sq += static_cast<double>(p[i]) * p[i];
  if (sq <= 0) return;
  const double inv = 1.0 / std::sqrt(sq);
  if (inv > static_cast<double>(std::numeric_limits<float>::max())) {
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<float>(static_cast<double>(p[i]) * inv);
    return;
  }
  const auto inv_f = static_cast<float>(inv);
  for (std::size_t i = 0; i < n; ++i) p[i] *= inv_f;
}

std::vector<float> unit(const std::vector<float>& v) {
  std::vector<float> out(v);
  scale_to_unit(out.data(), out.size());
  return out;
}

}  // namespace

void normalize_rows(Array2D<float>& rows) {
  for (std::size_t r = 0; r < rows.rows; ++r) scale_to_unit(rows.row(r), rows.cols);
}

std::vector<ScoredRow> cosine_top_k(const Array2D<float>& unit_rows, const std::vector<float>& query, std::size_t k) {
  return cosine_top_k(unit_rows.values.data(), unit_rows.rows, unit_rows.cols, query, k);
}

std::vector<ScoredRow> cosine_top_k(const float* unit_rows, std::size_t rows, std::size_t cols, const std::vector<float>& query,
                                    std::size_t k) {
  if (query.size() != cols)
    throw Error("query vector has " + std::to_string(query.size()) + " values, the bank's vectors " + std::to_string(cols));
  if (rows == 0 || k == 0) return {};
  const std::vector<float> q = unit(query);
  std::vector<float> scores(rows);
  cblas_sgemv(CblasRowMajor, CblasNoTrans, blas_int(rows), blas_int(cols), 1.0f, unit_rows, blas_int(cols), q.data(), 1, 0.0f,
              scores.data(), 1);
  k = std::min(k, rows);
  std::vector<std::size_t> order(rows);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto better = [&](std::size_t a, std::size_t b) { return scores[a] > scores[b] || (scores[a] == scores[b] && a < b); };
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(), better);
  std::vector<ScoredRow> out;
  out.reserve(k);
  for (std::size_t i = 0; i < k; ++i) out.push_back({order[i], scores[order[i]]});
  return out;
}

float cosine_similarity(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) throw Error("cosine similarity of vectors of " + std::to_string(a.size()) + " and " +
                                        std::to_string(b.size()) + " values");
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += static_cast<double>(a[i]) * b[i];
    aa += static_cast<double>(a[i]) * a[i];
    bb += static_cast<double>(b[i]) * b[i];
  }
  if (aa <= 0 || bb <= 0) return 0.f;
  return static_cast<float>(ab / std::sqrt(aa * bb));
}

}  // namespace zsm
