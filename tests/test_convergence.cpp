// Convergence numerics (experiments/sweep/convergence.*) on synthetic data of known order:
// Richardson extrapolation recovers the limit and the order; paired differences and their SE.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/random_stream.hpp"
#include "experiments/sweep/convergence.hpp"

namespace droptort {
namespace {

std::vector<double> ladder(double h0, double ratio, int levels) {
    std::vector<double> h;
    for (int k = 0; k < levels; ++k) h.push_back(h0 / std::pow(ratio, k));
    return h;
}

TEST(Convergence, RichardsonRecoversLimitAndOrderOfExactData) {
    for (double order : {0.5, 1.0, 1.7, 2.0})
        for (double ratio : {2.0, 3.0}) {
            // Step sizes in units where the error C h^p is far above rounding at every level.
            const std::vector<double> h = ladder(0.2, ratio, 4);
            std::vector<double> t;
            for (double x : h) t.push_back(1.523 - 0.5 * std::pow(x, order));
            const RichardsonEstimate e = richardson(h, t);
            EXPECT_NEAR(e.order, order, 1e-6) << order << " " << ratio;
            EXPECT_NEAR(e.limit, 1.523, 1e-9) << order << " " << ratio;
            EXPECT_EQ(e.ratio, ratio);
            // The first-order limit is exact only for first-order data: T rises towards the
            // limit here, so it falls short of it for p < 1 (between the finest level and the
            // limit) and overshoots it for p > 1.
            if (order == 1.0) {
                EXPECT_NEAR(e.limit_assumed, 1.523, 1e-9);
            } else if (order < 1.0) {
                EXPECT_LT(e.limit_assumed, 1.523 - 1e-6);
                EXPECT_GT(e.limit_assumed, t.back());
            } else {
                EXPECT_GT(e.limit_assumed, 1.523 + 1e-6);
            }
        }
}

TEST(Convergence, OrderIsUndefinedWhenTheDifferencesChangeSign) {
    EXPECT_TRUE(std::isnan(observed_order(1.0, 1.1, 1.05, 2.0)));
    EXPECT_TRUE(std::isnan(observed_order(1.0, 1.0, 1.2, 2.0)));
    const double h[] = {4e-5, 2e-5, 1e-5};
    const double t[] = {1.30, 1.35, 1.33};
    const RichardsonEstimate e = richardson(h, t);
    EXPECT_TRUE(std::isnan(e.order));
    EXPECT_TRUE(std::isnan(e.limit));
    EXPECT_NEAR(e.limit_assumed, 1.33 + (1.33 - 1.35), 1e-12);  // first order from the two finest
}

TEST(Convergence, RichardsonRejectsLaddersWithoutOneRatio) {
    const double t[] = {1, 2, 3};
    const double uneven[] = {4e-5, 2e-5, 5e-6};
    const double rising[] = {1e-5, 2e-5, 4e-5};
    EXPECT_THROW(richardson(uneven, t), std::invalid_argument);
    EXPECT_THROW(richardson(rising, t), std::invalid_argument);
    EXPECT_THROW(richardson(std::span<const double>(uneven, 1), std::span<const double>(t, 1)),
                 std::invalid_argument);
}

TEST(Convergence, BootstrapKeepsMediaPairedAcrossLevels) {
    // Each medium has its own offset, shared by every level (as a medium's T is): the levels'
    // differences are exact, so the order is recovered exactly and its SE vanishes, while the
    // limit carries the medium sample's mean offset and the SE of that mean.
    RandomStream rng(5, 0);
    const std::vector<double> h = ladder(4e-5, 2.0, 4);
    const int media = 200;
    std::vector<double> offset(media);
    for (double& u : offset) u = rng.uniform(-0.1, 0.1);
    std::vector<std::vector<double>> v(h.size(), std::vector<double>(media));
    for (std::size_t l = 0; l < h.size(); ++l)
        for (int j = 0; j < media; ++j)
            v[l][static_cast<std::size_t>(j)] =
                1.5 - 3.0 * h[l] + offset[static_cast<std::size_t>(j)];
    v[2][7] = NAN;  // a medium without exits at one level leaves every level
    const RichardsonWithErrors r = richardson_bootstrap(h, v, 1.0, 300, 9);
    EXPECT_EQ(r.media, media - 1);
    double mean_offset = 0;
    for (int j = 0; j < media; ++j)
        mean_offset += j == 7 ? 0.0 : offset[static_cast<std::size_t>(j)];
    mean_offset /= media - 1;
    EXPECT_NEAR(r.estimate.order, 1.0, 1e-6);
    EXPECT_NEAR(r.estimate.limit, 1.5 + mean_offset, 1e-9);
    EXPECT_LT(r.se_order, 1e-6);
    // SE of a mean of uniform(-0.1, 0.1) over 199 media: 0.2 / sqrt(12 * 199) = 0.0041.
    EXPECT_NEAR(r.se_limit, 0.2 / std::sqrt(12.0 * 199), 0.0012);
    EXPECT_NEAR(r.level_se[0], 0.2 / std::sqrt(12.0 * 199), 0.0012);
    // The distance of each level from the limit is paired too: exact, with no spread.
    for (double se : r.se_minus_limit) EXPECT_LT(se, 1e-9);
    EXPECT_EQ(r.undefined_order_fraction, 0.0);
}

TEST(Convergence, BootstrapErrorsCoverNoisyData) {
    // Independent noise per medium and level (droplets decorrelate when dt changes): the
    // estimate lands within a few bootstrap SEs of the truth, the SEs are finite and the
    // order's SE is wider than the limit's first-order SE (three levels against two).
    RandomStream rng(11, 0);
    const std::vector<double> h = ladder(4e-5, 2.0, 4);
    const int media = 400;
    std::vector<double> offset(media);
    for (double& u : offset) u = rng.uniform(-0.1, 0.1);
    std::vector<std::vector<double>> v(h.size(), std::vector<double>(media));
    for (std::size_t l = 0; l < h.size(); ++l)
        for (int j = 0; j < media; ++j)
            v[l][static_cast<std::size_t>(j)] = 1.4 - 2000.0 * h[l] +
                                                offset[static_cast<std::size_t>(j)] +
                                                rng.uniform(-0.02, 0.02);
    double mean_offset = 0;
    for (double u : offset) mean_offset += u;
    mean_offset /= media;
    const RichardsonWithErrors r = richardson_bootstrap(h, v, 1.0, 400, 3);
    ASSERT_TRUE(std::isfinite(r.se_order));
    EXPECT_NEAR(r.estimate.order, 1.0, 4 * r.se_order);
    EXPECT_NEAR(r.estimate.limit_assumed, 1.4 + mean_offset, 4 * r.se_limit_assumed);
    EXPECT_GT(r.se_limit_assumed, 0.0);
    EXPECT_LT(r.se_order, 0.5);  // 400 media resolve the order of a 0.04 drift
}

TEST(Convergence, PairedDifferenceSkipsIncompletePairs) {
    const double a[] = {1.0, 2.0, NAN, 4.0, 5.0};
    const double b[] = {1.5, 2.1, 3.0, NAN, 5.4};
    const PairedDifference d = paired_difference(a, b);
    EXPECT_EQ(d.pairs, 3);
    EXPECT_NEAR(d.mean, (0.5 + 0.1 + 0.4) / 3, 1e-12);
    // sample SD of {0.5, 0.1, 0.4} / sqrt(3)
    const double m = 1.0 / 3,
                 sd = std::sqrt(
                     ((0.5 - m) * (0.5 - m) + (0.1 - m) * (0.1 - m) + (0.4 - m) * (0.4 - m)) / 2);
    EXPECT_NEAR(d.se, sd / std::sqrt(3.0), 1e-12);
    const double one_a[] = {1.0}, one_b[] = {2.0};
    EXPECT_TRUE(std::isnan(paired_difference(one_a, one_b).se));
}

TEST(Convergence, PairingRemovesTheSharedMediumVariance) {
    // Two variants that share each medium's offset and differ by 0.01: the paired SE is set by
    // the small independent noise, far below the SE of either mean.
    RandomStream rng(2, 0);
    std::vector<double> a, b;
    for (int j = 0; j < 300; ++j) {
        const double u = rng.uniform(-0.2, 0.2);
        a.push_back(1.4 + u + rng.uniform(-0.005, 0.005));
        b.push_back(1.41 + u + rng.uniform(-0.005, 0.005));
    }
    const PairedDifference d = paired_difference(a, b);
    EXPECT_NEAR(d.mean, 0.01, 4 * d.se);
    EXPECT_LT(d.se, 0.001);
}

}  // namespace
}  // namespace droptort
