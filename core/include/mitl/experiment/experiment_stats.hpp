#pragma once
/// \file experiment_stats.hpp
/// The statistics of an experiment summary: a confidence interval for a share (Wilson score)
/// and quantiles with distribution-free confidence intervals from order statistics (binomial).
#include <cstddef>
#include <optional>
#include <vector>

namespace mitl {

/// The normal quantile of a two-sided 95% interval.
inline constexpr double kZ95 = 1.959963984540054;

/// A closed interval [lo, hi] of a statistic (named apart from formula.hpp's mitl::Interval, a
/// time window, so that both headers can meet in one translation unit).
struct ConfidenceInterval {
  double lo = 0;
  double hi = 0;
};

/// The Wilson score interval of a binomial share `successes` / `n` at normal quantile `z`:
/// (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n), clamped to [0, 1]. It stays inside
/// [0, 1] and is not degenerate at 0 or n successes, unlike the Wald interval. n = 0 gives
/// [0, 1]. Throws InvalidArgument when successes > n or z is not positive.
[[nodiscard]] ConfidenceInterval wilson_interval(std::size_t successes, std::size_t n, double z = kZ95);

/// P(B <= k) for B ~ Binomial(n, p), summed in log space (exact to rounding for any n we use).
/// k < 0 gives 0, k >= n gives 1. Throws InvalidArgument when p is outside [0, 1].
[[nodiscard]] double binomial_cdf(long long k, long long n, double p);

/// The q-quantile of `values` by linear interpolation between order statistics (Hyndman-Fan
/// type 7, R's and numpy's default): with the sorted values x_1..x_n and h = (n-1) q + 1, the
/// value x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)). Throws InvalidArgument when
/// `values` is empty or q is outside [0, 1].
[[nodiscard]] double quantile(std::vector<double> values, double q);

/// A quantile with its order-statistic confidence interval.
struct QuantileEstimate {
  double value = 0;           ///< quantile()
  std::optional<double> lo;   ///< x_l, or nullopt: no sample is low enough (unbounded below)
  std::optional<double> hi;   ///< x_u, or nullopt: unbounded above (too few samples)
  std::size_t lo_rank = 0;    ///< l (1-based), 0 when unbounded
  std::size_t hi_rank = 0;    ///< u (1-based), 0 when unbounded
  double coverage = 0;        ///< P(x_l <= true quantile <= x_u) = P(l <= B < u), B ~ Bin(n, q)
};

/// The q-quantile of `values` with a distribution-free confidence interval [x_l, x_u] of at
/// least `confidence` from the order statistics: B ~ Binomial(n, q) counts the samples below
/// the true quantile, l is the largest rank with P(B <= l-1) <= (1-confidence)/2 and u the
/// smallest with P(B <= u-1) >= 1 - (1-confidence)/2 (equal tails). A side whose rank falls
/// outside 1..n is unbounded (e.g. the 90th percentile of fewer than 36 samples has no upper
/// bound at 95%). Throws InvalidArgument when `values` is empty, q or confidence is outside
/// (0, 1).
[[nodiscard]] QuantileEstimate quantile_with_ci(std::vector<double> values, double q, double confidence = 0.95);

}  // namespace mitl
