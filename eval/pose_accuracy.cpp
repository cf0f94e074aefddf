#include "eval/pose_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace zsm {
namespace {

void check_shapes(const Array2D<double>& predicted, const Array2D<double>& truth,
                  const std::vector<std::size_t>& evaluated) {
  if (predicted.rows != truth.rows || predicted.cols != truth.cols)
    throw Error("pose accuracy: predicted poses (" + std::to_string(predicted.rows) + " x " +
                std::to_string(predicted.cols) + ") and ground truth (" + std::to_string(truth.rows) + " x " +
                std::to_string(truth.cols) + ") differ in shape");
  if (truth.cols % 2 != 0) throw Error("pose accuracy: an odd number of pose columns (" + std::to_string(truth.cols) + ")");
  for (std::size_t k : evaluated)
    if (k >= truth.cols / 2) throw Error("pose accuracy: joint position " + std::to_string(k) + " is outside the array");
}

}  // namespace

double pose_l1(const Array2D<double>& predicted, const Array2D<double>& truth, const std::vector<std::size_t>& evaluated) {
  check_shapes(predicted, truth, evaluated);
  if (truth.rows == 0 || evaluated.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t J = truth.cols / 2;
  double sum = 0;
  for (std::size_t t = 0; t < truth.rows; ++t)
    for (std::size_t k : evaluated)
      sum += std::abs(predicted.at(t, k) - truth.at(t, k)) + std::abs(predicted.at(t, J + k) - truth.at(t, J + k));
  return sum / static_cast<double>(truth.rows * evaluated.size() * 2);
}

double pose_pck(const Array2D<double>& predicted, const Array2D<double>& truth, const std::vector<std::size_t>& evaluated,
                double alpha) {
  check_shapes(predicted, truth, evaluated);
  if (truth.rows == 0 || evaluated.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t J = truth.cols / 2;
  std::size_t correct = 0;
  for (std::size_t t = 0; t < truth.rows; ++t) {
    const double* g = truth.row(t);
    const auto [x0, x1] = std::minmax_element(g, g + J);
    const auto [y0, y1] = std::minmax_element(g + J, g + 2 * J);
    const double threshold = alpha * std::max(*x1 - *x0, *y1 - *y0);
    for (std::size_t k : evaluated) {
      const double d = std::hypot(predicted.at(t, k) - g[k], predicted.at(t, J + k) - g[J + k]);
      if (d < threshold) ++correct;
    }
  }
  return static_cast<double>(correct) / static_cast<double>(truth.rows * evaluated.size());
}

PoseAccuracy pose_accuracy(const Array2D<double>& predicted, const Array2D<double>& truth,
                           const std::vector<std::size_t>& evaluated) {
  PoseAccuracy a;
  a.l1 = pose_l1(predicted, truth, evaluated);
  a.pck_01 = pose_pck(predicted, truth, evaluated, 0.1);
  a.pck_02 = pose_pck(predicted, truth, evaluated, 0.2);
  a.pck = (a.pck_01 + a.pck_02) / 2;
  return a;
}

}  // namespace zsm
