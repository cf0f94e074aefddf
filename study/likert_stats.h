#pragma once
// The statistics of a perceptual study's 5-point ratings: a mean with its Student-t confidence
// interval, one-sample and paired t-tests (two-sided), and Holm's step-down adjustment for the
// family of pairwise tests. Plain functions on plain numbers. A figure a sample cannot give (a
// spread from one value; an interval or a test from fewer than two values, or from values that are
// all the same, to 1e-9 of their size: rounding is no spread) is NaN, never a number that looks like a result: a zero-width interval, or a p of
// 0 or 1, would read as certainty and as a test that ran.
#include <cstddef>
#include <vector>

namespace zsm {

struct MeanInterval {
  std::size_t n = 0;
  double mean = 0;  // NaN when n = 0
  double sd = 0;    // sample standard deviation (n - 1); NaN when n < 2
  double low = 0;   // confidence interval; NaN when n < 2 or the values have no spread
  double high = 0;
};

struct TTest {
  std::size_t n = 0;
  double mean_difference = 0;  // mean(x) - mu, or mean(a - b); NaN when n = 0
  double t = 0;                // t, df and p are NaN when n < 2, t and p when the values are all equal (no test)
  double df = 0;
  double p = 1;                // two-sided
};

// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double regularized_incomplete_beta(double a, double b, double x);
// P(T <= t) for Student's t with df > 0 degrees of freedom.
double student_t_cdf(double t, double df);
// The t with P(T <= t) = p, 0 < p < 1.
double student_t_quantile(double p, double df);

// Throws std::invalid_argument for a level outside (0, 1).
MeanInterval mean_interval(const std::vector<double>& x, double level = 0.95);
TTest one_sample_t_test(const std::vector<double>& x, double mu);
// Throws std::invalid_argument when a and b differ in length.
TTest paired_t_test(const std::vector<double>& a, const std::vector<double>& b);
// Holm-Bonferroni adjusted p-values, in the order of `p` (each at most 1, monotone in rank). A NaN
// p (a test that could not run) stays NaN and is not counted in the family.
std::vector<double> holm_adjust(const std::vector<double>& p);

}  // namespace zsm
