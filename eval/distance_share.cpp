#include "eval/distance_share.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace zsm {

double distance_share(double distance, double source_distance) {
  const double total = distance + source_distance;
  if (!(total > 0)) return std::numeric_limits<double>::quiet_NaN();
  return distance / total;
}

DistanceShare distance_share(const std::vector<double>& x, const std::vector<double>& source,
                             const std::vector<double>& target, const BootstrapResamples& resamples) {
  if (x.size() != source.size() || x.size() != target.size() || resamples.items() != x.size())
    throw Error("distance share: " + std::to_string(x.size()) + " system values, " + std::to_string(source.size()) +
                " source values, " + std::to_string(target.size()) + " target values and resamples over " +
                std::to_string(resamples.items()) + " pairs");
  const auto mean_distance = [&](const std::vector<double>& v, const std::vector<std::size_t>& idx) {
    double s = 0;
    for (std::size_t i : idx) s += std::abs(v[i] - target[i]);
    return s / static_cast<double>(idx.size());
  };
  DistanceShare d;
  d.source_distance = bootstrap_estimate(resamples, [&](const auto& idx) { return mean_distance(source, idx); });
  d.distance = bootstrap_estimate(resamples, [&](const auto& idx) { return mean_distance(x, idx); });
  d.share = bootstrap_estimate(
      resamples, [&](const auto& idx) { return distance_share(mean_distance(x, idx), mean_distance(source, idx)); });
  return d;
}

}  // namespace zsm
