#include "eval/pca.h"

#include <cblas.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace zsm {

namespace {

// cblas sizes are int in Debian's cblas.h (netlib's CBLAS_INT) and OpenBLAS's own (blasint).
int blas_int(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("matrix of " + std::to_string(n) + " rows or columns: too large for BLAS");
  return static_cast<int>(n);
}

// Eigen-decomposition of a small symmetric matrix (m x m, row-major) by cyclic Jacobi rotations:
// eigenvalues in `values`, eigenvectors in the columns of `vectors`.
void jacobi_eigen(std::vector<double> a, std::size_t m, std::vector<double>& values, std::vector<double>& vectors) {
  vectors.assign(m * m, 0.0);
  for (std::size_t i = 0; i < m; ++i) vectors[i * m + i] = 1.0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0;
    for (std::size_t p = 0; p < m; ++p)
      for (std::size_t q = p + 1; q < m; ++q) off += a[p * m + q] * a[p * m + q];
    if (off < 1e-30) break;
    for (std::size_t p = 0; p < m; ++p)
      for (std::size_t q = p + 1; q < m; ++q) {
        const double apq = a[p * m + q];
        if (std::abs(apq) < 1e-300) continue;
        const double theta = (a[q * m + q] - a[p * m + p]) / (2 * apq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (std::size_t k = 0; k < m; ++k) {  // columns p, q
          const double akp = a[k * m + p], akq = a[k * m + q];
          a[k * m + p] = c * akp - s * akq;
          a[k * m + q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < m; ++k) {  // rows p, q
          const double apk = a[p * m + k], aqk = a[q * m + k];
          a[p * m + k] = c * apk - s * aqk;
          a[q * m + k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < m; ++k) {
          const double vkp = vectors[k * m + p], vkq = vectors[k * m + q];
          vectors[k * m + p] = c * vkp - s * vkq;
          vectors[k * m + q] = s * vkp + c * vkq;
        }
      }
  }
  values.resize(m);
  for (std::size_t i = 0; i < m; ++i) values[i] = a[i * m + i];
}

// Orthonormalises the m columns of q (d x m, row-major, m <= d) in place (modified Gram-Schmidt,
// twice); a column that collapses is replaced by the next unit vector that does not.
void orthonormalize(std::vector<double>& q, std::size_t d, std::size_t m) {
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t attempt = 0; attempt <= d; ++attempt) {
      if (attempt > 0)
        for (std::size_t r = 0; r < d; ++r) q[r * m + j] = (r == (j + attempt - 1) % d) ? 1.0 : 0.0;
      for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < j; ++i) {
          double dot = 0;
          for (std::size_t r = 0; r < d; ++r) dot += q[r * m + i] * q[r * m + j];
          for (std::size_t r = 0; r < d; ++r) q[r * m + j] -= dot * q[r * m + i];
        }
      double norm = 0;
      for (std::size_t r = 0; r < d; ++r) norm += q[r * m + j] * q[r * m + j];
      norm = std::sqrt(norm);
      if (norm < 1e-9) continue;
      for (std::size_t r = 0; r < d; ++r) q[r * m + j] /= norm;
      break;
    }
  }
}

}  // namespace

PcaResult pca(const Array2D<float>& rows, std::size_t components) {
  const std::size_t n = rows.rows, d = rows.cols;
  if (components == 0 || components > d)
    throw Error("PCA: " + std::to_string(components) + " components of " + std::to_string(d) + "-dimensional rows");
  PcaResult out;
  out.mean.assign(d, 0.f);
  {
    std::vector<double> sum(d, 0.0);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < d; ++c) sum[c] += rows.at(r, c);
    for (std::size_t c = 0; c < d; ++c) out.mean[c] = n ? static_cast<float>(sum[c] / static_cast<double>(n)) : 0.f;
  }
  out.axes = Array2D<float>(components, d);
  out.variances.assign(components, 0.0);
  out.projections = Array2D<float>(n, components);
  if (n < 2) {
    for (std::size_t k = 0; k < components; ++k) out.axes.at(k, k) = 1.f;
    return out;
  }
  Array2D<float> centred = rows;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < d; ++c) centred.at(r, c) -= out.mean[c];
  std::vector<float> cov_f(d * d, 0.f);
  cblas_ssyrk(CblasRowMajor, CblasUpper, CblasTrans, blas_int(d), blas_int(n),
              1.0f / static_cast<float>(n - 1), centred.values.data(), blas_int(d), 0.0f, cov_f.data(),
              blas_int(d));
  std::vector<double> cov(d * d);
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = i; j < d; ++j) cov[i * d + j] = cov[j * d + i] = cov_f[i * d + j];

  // Orthogonal iteration on a few more vectors than asked (faster convergence), then
  // Rayleigh-Ritz: the eigenvectors of Q^T C Q rotate Q onto the principal axes.
  const std::size_t m = std::min(d, components + 4);
  std::vector<double> q(d * m);
  for (std::size_t r = 0; r < d; ++r)
    for (std::size_t j = 0; j < m; ++j) q[r * m + j] = std::sin(static_cast<double>(r * m + j) * 12.9898 + 1.0);
  orthonormalize(q, d, m);
  std::vector<double> z(d * m);
  for (int it = 0; it < 500; ++it) {
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, blas_int(d), blas_int(m),
                blas_int(d), 1.0, cov.data(), blas_int(d), q.data(), blas_int(m), 0.0,
                z.data(), blas_int(m));
    orthonormalize(z, d, m);
    double change = 0;  // 1 - |cos| between old and new leading columns
    for (std::size_t j = 0; j < components; ++j) {
      double dot = 0;
      for (std::size_t r = 0; r < d; ++r) dot += z[r * m + j] * q[r * m + j];
      change = std::max(change, 1 - std::abs(dot));
    }
    q.swap(z);
    if (change < 1e-14) break;
  }
  std::vector<double> cq(d * m), t(m * m);
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, blas_int(d), blas_int(m),
              blas_int(d), 1.0, cov.data(), blas_int(d), q.data(), blas_int(m), 0.0,
              cq.data(), blas_int(m));
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, blas_int(m), blas_int(m),
              blas_int(d), 1.0, q.data(), blas_int(m), cq.data(), blas_int(m), 0.0,
              t.data(), blas_int(m));
  std::vector<double> values, vectors;
  jacobi_eigen(t, m, values, vectors);
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  for (std::size_t k = 0; k < components; ++k) {
    const std::size_t e = order[k];
    std::vector<double> axis(d, 0.0);
    for (std::size_t r = 0; r < d; ++r)
      for (std::size_t j = 0; j < m; ++j) axis[r] += q[r * m + j] * vectors[j * m + e];
    std::size_t biggest = 0;
    for (std::size_t r = 1; r < d; ++r)
      if (std::abs(axis[r]) > std::abs(axis[biggest])) biggest = r;
    const double sign = axis[biggest] < 0 ? -1.0 : 1.0;
    for (std::size_t r = 0; r < d; ++r) out.axes.at(k, r) = static_cast<float>(sign * axis[r]);
    out.variances[k] = std::max(0.0, values[e]);
  }
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, blas_int(n), blas_int(components),
              blas_int(d), 1.0f, centred.values.data(), blas_int(d), out.axes.values.data(),
              blas_int(d), 0.0f, out.projections.values.data(), blas_int(components));
  return out;
}

}  // namespace zsm
