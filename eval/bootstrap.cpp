#include "eval/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace zsm {
namespace {

// Uniform in [0, n) by rejection (no modulo bias), from the raw 64-bit engine output.
std::size_t draw_below(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t bound = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return static_cast<std::size_t>(x % bound);
}

}  // namespace

BootstrapResamples::BootstrapResamples(std::size_t n, int resamples, std::uint64_t seed) : n_(n) {
  if (n == 0 || resamples <= 0) return;
  std::mt19937_64 rng(seed);
  samples_.resize(static_cast<std::size_t>(resamples));
  for (auto& s : samples_) {
    s.resize(n);
    for (auto& i : s) i = draw_below(rng, n);
  }
}

double sorted_quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Estimate bootstrap_estimate(const BootstrapResamples& resamples, const IndexStatistic& statistic, double level) {
  Estimate e;
  const std::size_t n = resamples.items();
  if (n == 0) return e;
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  e.value = statistic(all);
  e.n = n;
  std::vector<double> stats;
  stats.reserve(resamples.samples().size());
  for (const auto& s : resamples.samples()) {
    const double v = statistic(s);
    if (!std::isnan(v)) stats.push_back(v);
  }
  if (stats.empty()) {  // no resamples asked for (or none defined): the interval is the point
    e.low = e.high = e.value;
    return e;
  }
  std::sort(stats.begin(), stats.end());
  e.low = sorted_quantile(stats, (1 - level) / 2);
  e.high = sorted_quantile(stats, (1 + level) / 2);
  return e;
}

Estimate bootstrap_mean(const std::vector<double>& values, int resamples, std::uint64_t seed, double level) {
  std::vector<double> v;
  for (double x : values)
    if (!std::isnan(x)) v.push_back(x);
  const BootstrapResamples r(v.size(), resamples, seed);
  return bootstrap_estimate(
      r,
      [&](const std::vector<std::size_t>& idx) {
        double s = 0;
        for (std::size_t i : idx) s += v[i];
        return s / static_cast<double>(idx.size());
      },
      level);
}

}  // namespace zsm
