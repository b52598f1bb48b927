// Tests of the experiment statistics (core/include/mitl/experiment/experiment_stats.hpp): the
// Wilson interval against published values, quantiles, and order-statistic confidence intervals
// against the exact binomial computation and textbook ranks.
#include "mitl/experiment/experiment_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "mitl/base/error.hpp"

namespace {

using mitl::binomial_cdf;
using mitl::quantile;
using mitl::quantile_with_ci;
using mitl::wilson_interval;

TEST(Wilson, KnownValues) {
  // Newcombe (1998), Table I, and the usual worked examples (z = 1.96).
  struct Case {
    std::size_t k, n;
    double lo, hi;
  };
  for (const Case& c : {Case{8, 10, 0.4902, 0.9433}, Case{0, 10, 0.0, 0.2775}, Case{10, 10, 0.7225, 1.0},
                        Case{50, 100, 0.4038, 0.5962}, Case{30, 30, 0.8865, 1.0}, Case{1, 29, 0.0061, 0.1718},
                        Case{81, 263, 0.2553, 0.3662}}) {
    const mitl::ConfidenceInterval i = wilson_interval(c.k, c.n);
    EXPECT_NEAR(i.lo, c.lo, 1e-4) << c.k << "/" << c.n;
    EXPECT_NEAR(i.hi, c.hi, 1e-4) << c.k << "/" << c.n;
  }
}

TEST(Wilson, EdgesAndMisuse) {
  const mitl::ConfidenceInterval none = wilson_interval(0, 0);
  EXPECT_EQ(none.lo, 0);
  EXPECT_EQ(none.hi, 1);
  // Symmetric: k of n and n-k of n mirror each other.
  const mitl::ConfidenceInterval a = wilson_interval(3, 17), b = wilson_interval(14, 17);
  EXPECT_NEAR(a.lo, 1 - b.hi, 1e-12);
  EXPECT_NEAR(a.hi, 1 - b.lo, 1e-12);
  // A wider z gives a wider interval.
  const mitl::ConfidenceInterval w = wilson_interval(3, 17, 2.576);
  EXPECT_LT(w.lo, a.lo);
  EXPECT_GT(w.hi, a.hi);
  EXPECT_THROW((void)wilson_interval(3, 2), mitl::InvalidArgument);
  EXPECT_THROW((void)wilson_interval(1, 2, 0), mitl::InvalidArgument);
}

TEST(Binomial, CdfAgainstDirectSums) {
  EXPECT_NEAR(binomial_cdf(3, 10, 0.3), 0.6496107184, 1e-10);
  EXPECT_NEAR(binomial_cdf(1, 10, 0.5), 11.0 / 1024, 1e-12);
  EXPECT_NEAR(binomial_cdf(14, 30, 0.5), 0.4277678, 1e-7);
  EXPECT_EQ(binomial_cdf(-1, 10, 0.5), 0);
  EXPECT_EQ(binomial_cdf(10, 10, 0.5), 1);
  EXPECT_EQ(binomial_cdf(0, 10, 0), 1);
  EXPECT_EQ(binomial_cdf(9, 10, 1), 0);
  EXPECT_THROW((void)binomial_cdf(1, 10, 1.5), mitl::InvalidArgument);
}

TEST(Quantile, Type7Interpolation) {
  EXPECT_EQ(quantile({3, 1, 2}, 0.5), 2);
  EXPECT_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_NEAR(quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.1, 1e-12);  // numpy.percentile(..., 90)
  EXPECT_EQ(quantile({5}, 0.9), 5);
  EXPECT_EQ(quantile({2, 9}, 0), 2);
  EXPECT_EQ(quantile({2, 9}, 1), 9);
  EXPECT_THROW((void)quantile({}, 0.5), mitl::InvalidArgument);
  EXPECT_THROW((void)quantile({1}, 1.5), mitl::InvalidArgument);
}

std::vector<double> one_to(int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), 1.0);
  // Unsorted input: the function sorts.
  std::reverse(v.begin(), v.end());
  return v;
}

TEST(QuantileCi, TextbookRanks) {
  struct Case {
    int n;
    double q;
    std::size_t lo, hi;  // 1-based ranks, 0 = unbounded
    double coverage;
  };
  // Median of 10: [x2, x9]; of 30: [x10, x21]; of 100: [x40, x61] (Conover, Practical
  // Nonparametric Statistics, Table A3); the 90th percentile of 100: [x84, x96]; of 30: no upper
  // bound (P(B <= 29) = 1 - 0.9^30 < 0.975).
  for (const Case& c : {Case{10, 0.5, 2, 9, 0.978515625}, Case{30, 0.5, 10, 21, 0.9572260547},
                        Case{100, 0.5, 40, 61, 0.9647997998}, Case{100, 0.9, 84, 96, 0.9556901072},
                        Case{30, 0.9, 23, 0, 0.9922163808}, Case{50, 0.9, 41, 50, 0.9703082891},
                        Case{5, 0.5, 0, 0, 1.0}}) {
    const mitl::QuantileEstimate e = quantile_with_ci(one_to(c.n), c.q);
    EXPECT_EQ(e.lo_rank, c.lo) << c.n << " " << c.q;
    EXPECT_EQ(e.hi_rank, c.hi) << c.n << " " << c.q;
    EXPECT_NEAR(e.coverage, c.coverage, 1e-9) << c.n << " " << c.q;
    // On 1..n the order statistic x_r is r itself.
    if (c.lo) {
      EXPECT_EQ(e.lo, static_cast<double>(c.lo));
    } else {
      EXPECT_FALSE(e.lo.has_value());
    }
    if (c.hi) {
      EXPECT_EQ(e.hi, static_cast<double>(c.hi));
    } else {
      EXPECT_FALSE(e.hi.has_value());
    }
    EXPECT_GE(e.coverage, 0.95);
    EXPECT_EQ(e.value, quantile(one_to(c.n), c.q));
  }
}

TEST(QuantileCi, EqualTailsAtEveryRank) {
  // For every n up to 60, the ranks are the tightest with each tail at most 2.5%.
  for (int n = 1; n <= 60; ++n)
    for (double q : {0.1, 0.5, 0.9}) {
      const mitl::QuantileEstimate e = quantile_with_ci(one_to(n), q);
      if (e.lo_rank) {
        EXPECT_LE(binomial_cdf(static_cast<long long>(e.lo_rank) - 1, n, q), 0.025 + 1e-9);
        if (e.lo_rank < static_cast<std::size_t>(n)) {
          EXPECT_GT(binomial_cdf(static_cast<long long>(e.lo_rank), n, q), 0.025);
        }
      } else {
        EXPECT_GT(binomial_cdf(0, n, q), 0.025);
      }
      if (e.hi_rank) {
        EXPECT_GE(binomial_cdf(static_cast<long long>(e.hi_rank) - 1, n, q), 0.975 - 1e-9);
        if (e.hi_rank > 1) {
          EXPECT_LT(binomial_cdf(static_cast<long long>(e.hi_rank) - 2, n, q), 0.975);
        }
      } else {
        EXPECT_LT(binomial_cdf(n - 1, n, q), 0.975);
      }
    }
}

TEST(QuantileCi, TiesAndMisuse) {
  const mitl::QuantileEstimate e = quantile_with_ci(std::vector<double>(30, 15.27), 0.5);
  EXPECT_EQ(e.value, 15.27);
  EXPECT_EQ(e.lo, 15.27);
  EXPECT_EQ(e.hi, 15.27);
  EXPECT_THROW((void)quantile_with_ci({}, 0.5), mitl::InvalidArgument);
  EXPECT_THROW((void)quantile_with_ci({1, 2}, 0), mitl::InvalidArgument);
  EXPECT_THROW((void)quantile_with_ci({1, 2}, 0.5, 1), mitl::InvalidArgument);
}

}  // namespace
