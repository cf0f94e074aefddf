#include "eval/style_space.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "eval/cosine_top_k.h"
#include "storage/header_csv.h"

namespace zsm {
namespace {

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return x[i] < x[j]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double mean_rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = mean_rank;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.size() != b.size() || a.size() < 3) return nan;
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n, mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : nan;
}

StyleSpaceCheck check_style_space(const Array2D<float>& vectors, const std::vector<std::uint32_t>& speaker_of_row,
                                  const std::vector<std::string>& speakers, const std::vector<std::vector<float>>& means,
                                  const std::map<std::string, std::string>& condition_of,
                                  const std::map<std::string, std::vector<double>>& parameters) {
  StyleSpaceCheck out;
  const std::size_t dim = vectors.cols;
  for (std::size_t r = 0; r < vectors.rows; ++r) {
    const auto row = vectors.values.begin() + static_cast<std::ptrdiff_t>(r * dim);
    const std::vector<float> v(row, row + static_cast<std::ptrdiff_t>(dim));
    std::size_t best = 0;
    double best_cos = -2;
    for (std::size_t s = 0; s < means.size(); ++s) {
      if (means[s].size() != dim) continue;
      const double c = cosine_similarity(v, means[s]);
      if (c > best_cos) best_cos = c, best = s;
    }
    const std::string& own = speakers[speaker_of_row[r]];
    const auto it = condition_of.find(own);
    const std::string condition = it == condition_of.end() ? "unknown" : it->second;
    ++out.segments[condition];
    out.own[condition] += best == speaker_of_row[r] ? 1 : 0;
  }

  // Speakers with parameters, each parameter standardised over them.
  std::vector<std::size_t> with;
  for (std::size_t s = 0; s < speakers.size(); ++s)
    if (parameters.count(speakers[s]) && means[s].size() == dim) with.push_back(s);
  out.spearman = std::numeric_limits<double>::quiet_NaN();
  if (with.size() < 3) return out;
  const std::size_t p = parameters.at(speakers[with[0]]).size();
  std::vector<std::vector<double>> z(with.size(), std::vector<double>(p, 0.0));
  for (std::size_t k = 0; k < p; ++k) {
    double m = 0, sq = 0;
    for (std::size_t i = 0; i < with.size(); ++i) m += parameters.at(speakers[with[i]])[k];
    m /= static_cast<double>(with.size());
    for (std::size_t i = 0; i < with.size(); ++i) sq += std::pow(parameters.at(speakers[with[i]])[k] - m, 2);
    const double sd = std::sqrt(sq / static_cast<double>(with.size()));
    for (std::size_t i = 0; i < with.size(); ++i) z[i][k] = sd > 0 ? (parameters.at(speakers[with[i]])[k] - m) / sd : 0.0;
  }
  std::vector<double> style_distance, parameter_distance;
  for (std::size_t i = 0; i < with.size(); ++i)
    for (std::size_t j = i + 1; j < with.size(); ++j) {
      style_distance.push_back(1.0 - cosine_similarity(means[with[i]], means[with[j]]));
      double d = 0;
      for (std::size_t k = 0; k < p; ++k) d += (z[i][k] - z[j][k]) * (z[i][k] - z[j][k]);
      parameter_distance.push_back(std::sqrt(d));
    }
  out.speaker_pairs = style_distance.size();
  out.spearman = spearman_correlation(style_distance, parameter_distance);
  return out;
}

std::map<std::string, std::vector<double>> read_gesture_style_parameters(const std::string& path) {
  std::map<std::string, std::vector<double>> out;
  if (!std::filesystem::exists(path)) return out;
  static const char* kNumeric[] = {"amplitude", "stroke_duration", "gesture_rate", "rest_height", "elbow_out",
                                   "shoulder_tilt_deg", "body_turn", "sway_amplitude", "sway_frequency", "noise"};
  const HeaderCsv csv = read_header_csv(path, "cannot be read", "is empty: expected a header line (speaker,condition,amplitude,...)");
  std::vector<int> cols;
  for (const char* key : kNumeric) {
    cols.push_back(csv.column({key}));
    if (cols.back() < 0) throw InputError(path, std::string("has no column ") + key + " (a synthetic corpus' style_params.csv)");
  }
  const int speaker = csv.column({"speaker"}), hand = csv.column({"dominant_hand"});
  if (speaker < 0 || hand < 0) throw InputError(path, "has no speaker or dominant_hand column (a synthetic corpus' style_params.csv)");
  for (const auto& rec : csv.records) {
    std::vector<double> v;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::string text = rec.field(cols[k]);
      const auto x = parse_finite_double(text);
      if (!x) throw InputError(path, "line " + std::to_string(rec.line) + ": " + kNumeric[k] + " \"" + text + "\" is not a number");
      v.push_back(*x);
    }
    const std::string h = rec.field(hand);
    for (const char* name : {"right", "left", "both"}) v.push_back(h == name ? 1.0 : 0.0);
    out[rec.field(speaker)] = std::move(v);
  }
  return out;
}

}  // namespace zsm
