#include "mitl/experiment/experiment_stats.hpp"

#include <algorithm>
#include <cmath>

#include "mitl/base/error.hpp"

namespace mitl {

ConfidenceInterval wilson_interval(std::size_t successes, std::size_t n, double z) {
  if (successes > n) throw InvalidArgument("wilson_interval: more successes than trials");
  if (!(z > 0)) throw InvalidArgument("wilson_interval: z must be positive");
  if (n == 0) return {0, 1};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denom = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / denom;
  return {std::clamp(centre - half, 0.0, 1.0), std::clamp(centre + half, 0.0, 1.0)};
}

double binomial_cdf(long long k, long long n, double p) {
  if (!(p >= 0 && p <= 1)) throw InvalidArgument("binomial_cdf: p must be in [0, 1]");
  if (k < 0) return 0;
  if (k >= n) return 1;
  if (p == 0) return 1;
  if (p == 1) return 0;  // k < n
  const double lp = std::log(p), lq = std::log1p(-p);
  double sum = 0;
  for (long long i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(i) + 1) -
                            std::lgamma(static_cast<double>(n - i) + 1) + static_cast<double>(i) * lp +
                            static_cast<double>(n - i) * lq;
    sum += std::exp(log_term);
  }
  return std::min(sum, 1.0);
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw InvalidArgument("quantile of no values");
  if (!(q >= 0 && q <= 1)) throw InvalidArgument("quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

QuantileEstimate quantile_with_ci(std::vector<double> values, double q, double confidence) {
  if (values.empty()) throw InvalidArgument("quantile_with_ci of no values");
  if (!(q > 0 && q < 1)) throw InvalidArgument("quantile_with_ci: q must be in (0, 1)");
  if (!(confidence > 0 && confidence < 1)) throw InvalidArgument("quantile_with_ci: confidence must be in (0, 1)");
  std::sort(values.begin(), values.end());
  const auto n = static_cast<long long>(values.size());
  const double tail = (1 - confidence) / 2;
  // A tiny slack keeps ranks whose tail equals the bound up to rounding.
  constexpr double kSlack = 1e-12;
  QuantileEstimate e;
  e.value = quantile(values, q);
  // cdf[r] = P(B <= r - 1): the probability that fewer than r samples lie below the quantile.
  std::vector<double> cdf(static_cast<std::size_t>(n) + 1, 0.0);
  {
    const double lp = std::log(q), lq = std::log1p(-q), lgn = std::lgamma(static_cast<double>(n) + 1);
    double sum = 0;
    for (long long i = 0; i < n; ++i) {
      sum += std::exp(lgn - std::lgamma(static_cast<double>(i) + 1) - std::lgamma(static_cast<double>(n - i) + 1) +
                      static_cast<double>(i) * lp + static_cast<double>(n - i) * lq);
      cdf[static_cast<std::size_t>(i) + 1] = std::min(sum, 1.0);
    }
  }
  long long l = 0;  // largest l in 1..n with P(B <= l-1) <= tail
  for (long long r = 1; r <= n && cdf[static_cast<std::size_t>(r)] <= tail + kSlack; ++r) l = r;
  long long u = 0;  // smallest u in 1..n with P(B <= u-1) >= 1 - tail
  for (long long r = std::max<long long>(l, 1); r <= n; ++r)
    if (cdf[static_cast<std::size_t>(r)] >= 1 - tail - kSlack) {
      u = r;
      break;
    }
  const double below = l > 0 ? cdf[static_cast<std::size_t>(l)] : 0;
  const double upto = u > 0 ? cdf[static_cast<std::size_t>(u)] : 1;
  e.coverage = upto - below;
  if (l > 0) {
    e.lo_rank = static_cast<std::size_t>(l);
    e.lo = values[e.lo_rank - 1];
  }
  if (u > 0) {
    e.hi_rank = static_cast<std::size_t>(u);
    e.hi = values[e.hi_rank - 1];
  }
  return e;
}

}  // namespace mitl
