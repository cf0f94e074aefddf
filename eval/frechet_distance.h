#pragma once
// The Frechet distance between two distributions of vectors (pose frames, or features), each
// summarised by its mean and covariance, as Mix-StAGE's FID computes it (Ahuja et al. 2020; its
// src/evaluation/metrics.py class FID, itself from pytorch-fid):
//   d^2 = |mu1 - mu2|^2 + tr(C1 + C2 - 2 (C1 C2)^(1/2)),
// with the covariances unbiased (divided by N - 1) and, for pose frames, one sample per frame with
// the x and y of the evaluated joints as its coordinates. Mix-StAGE reports d^2 (no square root);
// so do we.
//
// tr (C1 C2)^(1/2) is computed as the sum of the square roots of the eigenvalues of the symmetric
// matrix C1^(1/2) C2 C1^(1/2) (the same trace: C1 C2 is similar to it), with Eigen's
// SelfAdjointEigenSolver; eigenvalues that rounding leaves slightly negative count as 0. This
// needs no complex arithmetic and no eps offset for singular covariances (few frames).
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// Running sums of vectors: enough for their mean and covariance, and mergeable (pooling frames
// of several sequences, bootstrap resamples of sequences).
struct GaussianMoments {
  std::size_t dim = 0;
  std::size_t count = 0;
  std::vector<double> sum;    // dim
  std::vector<double> outer;  // dim x dim, row-major: sum of x x^T

  GaussianMoments() = default;
  explicit GaussianMoments(std::size_t d) : dim(d), sum(d, 0.0), outer(d * d, 0.0) {}
  void add(const double* x);
  void merge(const GaussianMoments& other);  // Error when dims differ
  std::vector<double> mean() const;
  Array2D<double> covariance() const;  // unbiased; needs count >= 2 (else Error)
};

// Moments of the rows of `samples`, over the given columns (all columns when empty).
GaussianMoments row_moments(const Array2D<double>& samples, const std::vector<std::size_t>& columns = {});

// From means and covariances (Error on mismatched sizes).
double frechet_distance(const std::vector<double>& mean1, const Array2D<double>& cov1, const std::vector<double>& mean2,
                        const Array2D<double>& cov2);
// From moments: NaN when either side has fewer than 2 samples.
double frechet_distance(const GaussianMoments& a, const GaussianMoments& b);
// From samples (rows), over the given columns (all when empty).
double frechet_distance(const Array2D<double>& a, const Array2D<double>& b, const std::vector<std::size_t>& columns = {});

}  // namespace zsm
