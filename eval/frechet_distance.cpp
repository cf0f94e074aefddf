#include "eval/frechet_distance.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace zsm {

void GaussianMoments::add(const double* x) {
  for (std::size_t i = 0; i < dim; ++i) {
    sum[i] += x[i];
    double* row = outer.data() + i * dim;
    for (std::size_t j = 0; j < dim; ++j) row[j] += x[i] * x[j];
  }
  ++count;
}

void GaussianMoments::merge(const GaussianMoments& other) {
  if (other.dim != dim)
    throw Error("Gaussian moments of " + std::to_string(other.dim) + "-d vectors merged into " + std::to_string(dim) +
                "-d ones");
  for (std::size_t i = 0; i < dim; ++i) sum[i] += other.sum[i];
  for (std::size_t i = 0; i < outer.size(); ++i) outer[i] += other.outer[i];
  count += other.count;
}

std::vector<double> GaussianMoments::mean() const {
  std::vector<double> m(dim, std::numeric_limits<double>::quiet_NaN());
  if (count == 0) return m;
  for (std::size_t i = 0; i < dim; ++i) m[i] = sum[i] / static_cast<double>(count);
  return m;
}

Array2D<double> GaussianMoments::covariance() const {
  if (count < 2) throw Error("a covariance needs at least 2 samples, got " + std::to_string(count));
  const double n = static_cast<double>(count);
  Array2D<double> c(dim, dim);
  for (std::size_t i = 0; i < dim; ++i)
    for (std::size_t j = 0; j < dim; ++j) c.at(i, j) = (outer[i * dim + j] - sum[i] * sum[j] / n) / (n - 1);
  return c;
}

GaussianMoments row_moments(const Array2D<double>& samples, const std::vector<std::size_t>& columns) {
  std::vector<std::size_t> cols = columns;
  if (cols.empty())
    for (std::size_t c = 0; c < samples.cols; ++c) cols.push_back(c);
  for (std::size_t c : cols)
    if (c >= samples.cols)
      throw Error("column " + std::to_string(c) + " is outside an array of " + std::to_string(samples.cols) + " columns");
  GaussianMoments m(cols.size());
  std::vector<double> x(cols.size());
  for (std::size_t r = 0; r < samples.rows; ++r) {
    const double* row = samples.row(r);
    for (std::size_t i = 0; i < cols.size(); ++i) x[i] = row[cols[i]];
    m.add(x.data());
  }
  return m;
}

namespace {

Eigen::MatrixXd to_eigen(const Array2D<double>& a) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(a.rows), static_cast<Eigen::Index>(a.cols));
  for (std::size_t i = 0; i < a.rows; ++i)
    for (std::size_t j = 0; j < a.cols; ++j) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = a.at(i, j);
  return m;
}

// Square root of a symmetric positive semi-definite matrix (negative rounding noise clamped to 0).
Eigen::MatrixXd psd_sqrt(const Eigen::MatrixXd& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  const Eigen::VectorXd roots = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * roots.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

double frechet_distance(const std::vector<double>& mean1, const Array2D<double>& cov1, const std::vector<double>& mean2,
                        const Array2D<double>& cov2) {
  const std::size_t d = mean1.size();
  if (mean2.size() != d || cov1.rows != d || cov1.cols != d || cov2.rows != d || cov2.cols != d)
    throw Error("Frechet distance: means of sizes " + std::to_string(mean1.size()) + " and " +
                std::to_string(mean2.size()) + " with covariances " + std::to_string(cov1.rows) + " x " +
                std::to_string(cov1.cols) + " and " + std::to_string(cov2.rows) + " x " + std::to_string(cov2.cols));
  double mean_term = 0;
  for (std::size_t i = 0; i < d; ++i) mean_term += (mean1[i] - mean2[i]) * (mean1[i] - mean2[i]);
  const Eigen::MatrixXd c1 = to_eigen(cov1), c2 = to_eigen(cov2);
  // Symmetrise against rounding before the eigen-decompositions.
  const Eigen::MatrixXd s1 = psd_sqrt((c1 + c1.transpose()) / 2);
  const Eigen::MatrixXd inner = s1 * ((c2 + c2.transpose()) / 2) * s1;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig((inner + inner.transpose()) / 2, Eigen::EigenvaluesOnly);
  const double trace_sqrt = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  return mean_term + c1.trace() + c2.trace() - 2 * trace_sqrt;
}

double frechet_distance(const GaussianMoments& a, const GaussianMoments& b) {
  if (a.count < 2 || b.count < 2) return std::numeric_limits<double>::quiet_NaN();
  return frechet_distance(a.mean(), a.covariance(), b.mean(), b.covariance());
}

double frechet_distance(const Array2D<double>& a, const Array2D<double>& b, const std::vector<std::size_t>& columns) {
  return frechet_distance(row_moments(a, columns), row_moments(b, columns));
}

}  // namespace zsm
