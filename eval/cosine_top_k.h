#pragma once
// Exact nearest neighbours by cosine similarity over a contiguous float matrix: rows normalised
// once, then one matrix-vector product (cblas_sgemv) and a partial selection of the k best.
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

struct ScoredRow {
  std::size_t row = 0;
  float score = 0;  // cosine similarity in [-1, 1]
};

// Scales each row to unit length in place (an all-zero row stays zero and scores 0).
void normalize_rows(Array2D<float>& rows);

// The k rows of `unit_rows` (already normalised) most similar to `query` (any length, not zero),
// best first; ties by row index. Throws zsm::Error when the query's size is not rows.cols.
std::vector<ScoredRow> cosine_top_k(const Array2D<float>& unit_rows, const std::vector<float>& query, std::size_t k);
// The same over `rows` x `cols` unit rows at `unit_rows` (row-major; a memory-mapped file, say).
std::vector<ScoredRow> cosine_top_k(const float* unit_rows, std::size_t rows, std::size_t cols, const std::vector<float>& query,
                                    std::size_t k);

// Cosine similarity of two vectors of equal size (0 when either is zero).
float cosine_similarity(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace zsm
