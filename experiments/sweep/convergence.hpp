#pragma once
// Numerics of a convergence study (issue 15): paired differences between two variants of a
// sweep on the same media, and Richardson extrapolation of T(dt) to dt -> 0 with the
// observed order of convergence.
#include <cstdint>
#include <span>
#include <vector>

namespace droptort {

// Mean of b[k] - a[k] over the pairs where both are finite, and its standard error (sample
// SD / sqrt(n)). A pair is one medium (its per-medium mean T in each variant), so the SE is
// over media, the unit that is independent; NaN SE for fewer than 2 pairs.
struct PairedDifference {
    double mean = 0, se = 0;
    int pairs = 0;
};
PairedDifference paired_difference(std::span<const double> a, std::span<const double> b);

// Three levels h, r h, r^2 h of a quantity that converges as T(h) = T0 + C h^p:
// p = ln((T(r^2 h) - T(r h)) / (T(r h) - T(h))) / ln r. NaN when the two differences have
// opposite signs or either is zero (no order can be observed, e.g. within noise).
double observed_order(double t_fine, double t_mid, double t_coarse, double ratio);
// T0 from two levels h and r h and an order p: T(h) + (T(h) - T(r h)) / (r^p - 1).
double richardson_limit(double t_fine, double t_coarse, double ratio, double order);

// Richardson extrapolation over a ladder of step sizes with one ratio (h_0 > h_1 > ...,
// h_k / h_{k+1} = ratio): from the three finest levels, the observed order and the limit at
// that order; from the two finest, the limit at an assumed order.
struct RichardsonEstimate {
    double ratio = 0;
    double order = 0;          // observed, three finest levels (NaN: none observable)
    double limit = 0;          // at the observed order (NaN if the order is)
    double limit_assumed = 0;  // at assumed_order, two finest levels
    double assumed_order = 1;
};
// Throws std::invalid_argument unless h is strictly decreasing with one ratio (relative
// tolerance 1e-9) and has at least 3 levels (2 give only limit_assumed: order is NaN).
RichardsonEstimate richardson(std::span<const double> h, std::span<const double> t,
                              double assumed_order = 1.0);

// The same estimate with standard errors by the bootstrap over media: values[level][medium]
// are per-medium means (NaN: no exits); a medium enters only if it is finite at every level,
// so every replicate resamples whole media and keeps their pairing across levels.
struct RichardsonWithErrors {
    RichardsonEstimate estimate;
    std::vector<double> level_mean, level_se;  // per level, over the common media
    int media = 0;                             // common media
    double se_order = 0, se_limit = 0,
           se_limit_assumed = 0;          // bootstrap SDs over finite replicates
    double undefined_order_fraction = 0;  // replicates where no order was observable
    // SE of (level mean - limit) per level: how far each step size is from dt -> 0
    std::vector<double> se_minus_limit, se_minus_limit_assumed;
};
RichardsonWithErrors richardson_bootstrap(std::span<const double> h,
                                          const std::vector<std::vector<double>>& values,
                                          double assumed_order, int replicates, std::uint64_t seed);

}  // namespace droptort
