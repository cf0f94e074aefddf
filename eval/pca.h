#pragma once
// Principal component analysis of the rows of a float matrix (for the 2-D style map): the mean,
// the leading principal axes (unit vectors, by decreasing variance, each signed so that its
// largest-magnitude entry is positive) and the rows projected on them.
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

struct PcaResult {
  std::vector<float> mean;         // (D)
  Array2D<float> axes;             // (components, D)
  std::vector<double> variances;   // variance along each axis
  Array2D<float> projections;      // (N, components): (row - mean) . axis
};

// `components` <= D. Covariance by cblas_ssyrk, then orthogonal (subspace) iteration for the leading
// eigenvectors. Fewer than 2 rows: axes are the first unit vectors and projections 0.
PcaResult pca(const Array2D<float>& rows, std::size_t components);

}  // namespace zsm
