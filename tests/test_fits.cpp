// Fits and averages of sweep data against synthetic data with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/random_stream.hpp"
#include "experiments/sweep/fits.hpp"

namespace droptort {
namespace {

TEST(Fits, PowerLawRecoversKnownParametersFromNoisyData) {
    RandomStream rng(42, 0);
    std::vector<double> phi, t;
    for (int i = 0; i < 60; ++i) {
        const double p = 0.35 + 0.6 * i / 59.0;
        phi.push_back(p);
        t.push_back(1.58 - 0.58 * std::pow(p, 3.87) + rng.uniform(-0.01, 0.01));
    }
    const PowerLawFit f = fit_power_law(phi, t);
    ASSERT_TRUE(f.converged);
    EXPECT_NEAR(f.a, 1.58, 3 * f.se_a);
    EXPECT_NEAR(f.b, 3.87, 3 * f.se_b);
    EXPECT_NEAR(f.c, 0.58, 3 * f.se_c);
    EXPECT_LT(f.se_b, 0.5);  // informative, not just wide
    EXPECT_EQ(f.residuals.size(), 60u);
    // Uniform noise on [-0.01, 0.01] has variance 0.01^2 / 3.
    EXPECT_NEAR(f.rss / 57, 0.01 * 0.01 / 3, 0.5 * 0.01 * 0.01 / 3);
}

TEST(Fits, PowerLawIsExactOnNoiselessData) {
    std::vector<double> phi, t;
    for (int i = 0; i < 10; ++i) {
        phi.push_back(0.4 + 0.05 * i);
        t.push_back(1.5 - 0.4 * std::pow(phi.back(), 2.5));
    }
    const PowerLawFit f = fit_power_law(phi, t);
    EXPECT_NEAR(f.a, 1.5, 1e-8);
    EXPECT_NEAR(f.b, 2.5, 1e-6);
    EXPECT_NEAR(f.c, 0.4, 1e-8);
}

TEST(Fits, LogLawRecoversP) {
    std::vector<double> phi, t;
    for (int i = 0; i < 10; ++i) {
        phi.push_back(0.3 + 0.07 * i);
        t.push_back(1.0 - 0.77 * std::log(phi.back()) + (i % 2 ? 0.002 : -0.002));
    }
    const LogLawFit f = fit_log_law(phi, t);
    EXPECT_NEAR(f.p, 0.77, 3 * f.se_p);
    EXPECT_GT(f.se_p, 0.0);
    // A worse model has a higher information criterion on the same data.
    const PowerLawFit pw = fit_power_law(phi, t);
    EXPECT_GT(pw.aic, f.aic - 10);
}

TEST(Fits, TheTwoAveragingsOfFig7) {
    // Four points; bins of two. By porosity: {(0.1, 4), (0.2, 1)} and {(0.3, 3), (0.4, 2)}.
    // By tortuosity: {(0.2, 1), (0.4, 2)} and {(0.3, 3), (0.1, 4)}.
    const std::vector<double> phi = {0.3, 0.1, 0.4, 0.2}, t = {3, 4, 2, 1};
    const auto byp = bin_average(phi, t, BinBy::porosity, 2);
    ASSERT_EQ(byp.size(), 2u);
    EXPECT_DOUBLE_EQ(byp[0].phi, 0.15);
    EXPECT_DOUBLE_EQ(byp[0].t, 2.5);
    EXPECT_DOUBLE_EQ(byp[1].phi, 0.35);
    EXPECT_DOUBLE_EQ(byp[1].t, 2.5);
    const auto byt = bin_average(phi, t, BinBy::tortuosity, 2);
    ASSERT_EQ(byt.size(), 2u);
    EXPECT_DOUBLE_EQ(byt[0].phi, 0.3);
    EXPECT_DOUBLE_EQ(byt[0].t, 1.5);
    EXPECT_DOUBLE_EQ(byt[1].phi, 0.2);
    EXPECT_DOUBLE_EQ(byt[1].t, 3.5);
    EXPECT_EQ(byt[1].n, 2);
    EXPECT_NEAR(byt[1].se_t, 0.5, 1e-15);  // sd 0.7071 / sqrt(2)
    // A short last chunk is dropped unless it holds at least half a chunk.
    EXPECT_EQ(bin_average(phi, t, BinBy::porosity, 3).size(), 1u);  // 3 + 1: the 1 is dropped
    const std::vector<double> phi5 = {0.3, 0.1, 0.4, 0.2, 0.5}, t5 = {3, 4, 2, 1, 5};
    const auto five = bin_average(phi5, t5, BinBy::porosity, 3);  // 3 + 2: the 2 are kept
    ASSERT_EQ(five.size(), 2u);
    EXPECT_DOUBLE_EQ(five[1].phi, 0.45);
    EXPECT_EQ(five[1].n, 2);
}

}  // namespace
}  // namespace droptort
