#include "study/likert_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace zsm {
namespace {

// Continued fraction of the incomplete beta function (modified Lentz), for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double md = m;
    const double even = md * (b - md) * x / ((a + 2 * md - 1) * (a + 2 * md));
    d = 1.0 + even * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + even / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    const double odd = -(a + md) * (a + b + md) * x / ((a + 2 * md) * (a + 2 * md + 1));
    d = 1.0 + odd * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + odd / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1.0) < kEps) break;
  }
  return h;
}

double sample_mean(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

// A spread that is rounding, not data: values that are equal but for the last bits of their
// computation (participants' means of different answer counts, 4/3 as 1 + 1/3).
bool no_spread(double sd, double mean) { return !(sd > 1e-9 * std::max(1.0, std::fabs(mean))); }

double sample_sd(const std::vector<double>& x, double mean) {
  if (x.size() < 2) return 0;
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0) || !(x <= 1)) throw std::invalid_argument("regularized_incomplete_beta: a, b > 0 and x in [0, 1]");
  if (x == 0 || x == 1) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: df must be > 0");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * regularized_incomplete_beta(df / 2, 0.5, df / (df + t * t));  // P(T > |t|)
  return t >= 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0) || !(p < 1)) throw std::invalid_argument("student_t_quantile: p must be in (0, 1)");
  if (p == 0.5) return 0;
  // Bisection on the monotone CDF: bracket first, then halve to machine precision.
  double lo = -1, hi = 1;
  while (student_t_cdf(lo, df) > p) lo *= 2;
  while (student_t_cdf(hi, df) < p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * std::max(1.0, std::fabs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MeanInterval mean_interval(const std::vector<double>& x, double level) {
  if (!(level > 0) || !(level < 1)) throw std::invalid_argument("mean_interval: the level must be in (0, 1)");
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  MeanInterval r;
  r.n = x.size();
  r.mean = x.empty() ? kNone : sample_mean(x);
  r.sd = r.low = r.high = kNone;
  if (x.size() >= 2) r.sd = sample_sd(x, r.mean);
  if (x.size() >= 2 && !no_spread(r.sd, r.mean)) {
    const double half = student_t_quantile(0.5 + level / 2, static_cast<double>(x.size() - 1)) * r.sd /
                        std::sqrt(static_cast<double>(x.size()));
    r.low = r.mean - half;
    r.high = r.mean + half;
  }
  return r;
}

TTest one_sample_t_test(const std::vector<double>& x, double mu) {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  TTest r;
  r.n = x.size();
  r.mean_difference = x.empty() ? kNone : sample_mean(x) - mu;
  if (x.size() < 2) {
    r.t = r.df = r.p = kNone;
    return r;
  }
  r.df = static_cast<double>(x.size() - 1);
  const double mean = r.mean_difference + mu, sd = sample_sd(x, mean);
  const double se = sd / std::sqrt(static_cast<double>(x.size()));
  if (no_spread(sd, mean)) {  // every value the same: the t statistic is 0 / 0 or x / 0, no test (as R's t.test refuses)
    r.t = r.p = kNone;
    return r;
  }
  r.t = r.mean_difference / se;
  r.p = std::min(1.0, 2 * student_t_cdf(-std::fabs(r.t), r.df));
  return r;
}

TTest paired_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("paired_t_test: the samples differ in length");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return one_sample_t_test(d, 0);
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  std::vector<double> adjusted(p.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::size_t> order;  // the tests that ran
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  double running = 0;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    running = std::max(running, std::min(1.0, static_cast<double>(order.size() - rank) * p[order[rank]]));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

}  // namespace zsm
