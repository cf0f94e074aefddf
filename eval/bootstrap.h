#pragma once
// Percentile bootstrap confidence intervals (Efron): resample the n items (pairs) with
// replacement, recompute the statistic on each resample, and take the (1 - level) / 2 and
// (1 + level) / 2 quantiles of the resampled statistics (linear interpolation between order
// statistics, as numpy.percentile). Seeded: the same (n, resamples, seed) gives the same
// resamples on every platform (mt19937_64 with our own unbiased draw, not the standard library's
// implementation-defined distributions). One set of resamples can serve several statistics of the
// same items (a paired bootstrap: the share and its two distances move together).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace zsm {

// A figure with its 95 % (or `level`) interval and the number of items behind it. value is the
// statistic on all items; NaN (and n = 0) when there is nothing to measure.
struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};

class BootstrapResamples {
 public:
  // `resamples` index vectors of length n, each index uniform in [0, n).
  BootstrapResamples(std::size_t n, int resamples, std::uint64_t seed);
  std::size_t items() const { return n_; }
  const std::vector<std::vector<std::size_t>>& samples() const { return samples_; }

 private:
  std::size_t n_ = 0;
  std::vector<std::vector<std::size_t>> samples_;
};

using IndexStatistic = std::function<double(const std::vector<std::size_t>& indices)>;

// The statistic on all n items (indices 0..n-1) and its percentile interval over the resamples;
// resamples whose statistic is NaN are left out of the quantiles. n = 0: an empty Estimate.
Estimate bootstrap_estimate(const BootstrapResamples& resamples, const IndexStatistic& statistic, double level = 0.95);

// The mean of `values` with its interval (NaN values are dropped first, so n counts the rest).
Estimate bootstrap_mean(const std::vector<double>& values, int resamples, std::uint64_t seed, double level = 0.95);

// The q-quantile (0..1) of sorted values, linearly interpolated.
double sorted_quantile(const std::vector<double>& sorted, double q);

}  // namespace zsm
