// Exact union area of discs inside the box, against closed forms and Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/random_stream.hpp"
#include "core/union_area.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

constexpr double pi = std::numbers::pi;

// Area of a disc of radius r below a chord at distance h from the centre... above: the cap.
double cap_area(double r, double h) { return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h); }

TEST(UnionArea, SingleDiscInside) {
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.4, 0.6, 0.1}})), pi * 0.01, 1e-15);
}

TEST(UnionArea, DiscAcrossThePeriodicSeamCountsOnce) {
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.02, 0.5, 0.1}})), pi * 0.01, 1e-15);
    EXPECT_NEAR(union_area_in_box(test::medium_of({{1.0, 0.5, 0.1}})), pi * 0.01, 1e-15);
}

TEST(UnionArea, WallsCutADiscAtTheSide) {
    // Without periodicity the part beyond x = 0 is outside the box.
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.0, 0.5, 0.1}}, false)), 0.5 * pi * 0.01, 1e-15);
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.03, 0.5, 0.1}}, false)),
                pi * 0.01 - cap_area(0.1, 0.03), 1e-15);
}

TEST(UnionArea, TopAndBottomCutTheDisc) {
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.5, 0.96, 0.1}})), pi * 0.01 - cap_area(0.1, 0.04),
                1e-15);
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.5, 0.0, 0.1}})), 0.5 * pi * 0.01, 1e-15);
}

TEST(UnionArea, TwoOverlappingDiscsLoseTheirLens) {
    const double r = 0.1, d = 0.12;
    const double lens = 2.0 * cap_area(r, 0.5 * d);
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.4, 0.5, r}, {0.4 + d, 0.5, r}})),
                2.0 * pi * r * r - lens, 1e-15);
    // Rotated pair: the sweep in y must give the same area.
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.4, 0.4, r}, {0.4 + d / std::sqrt(2.0), 0.4 + d / std::sqrt(2.0), r}})),
                2.0 * pi * r * r - lens, 1e-14);
    // A disc inside another adds nothing.
    EXPECT_NEAR(union_area_in_box(test::medium_of({{0.5, 0.5, 0.2}, {0.55, 0.5, 0.05}})), pi * 0.04, 1e-15);
}

TEST(UnionArea, RandomMediumAgreesWithMonteCarlo) {
    for (std::uint64_t seed : {3, 4}) {
        MediumSpec s;
        s.porosity = 0.5;
        s.seed = seed;
        s.radius = 0.03;
        s.radius_max = 0.08;
        const Medium m = generate_medium(s);
        RandomStream rng(99, seed);
#ifdef DROPTORT_SANITIZED
        const int n = 200'000;  // this loop is the test's own code, at -O0 there; the bound scales
#else
        const int n = 2'000'000;
#endif
        long inside = 0;
        for (int k = 0; k < n; ++k) {
            const double x = rng.uniform(), y = rng.uniform();
            for (const Grain& g : m.grains) {
                double dx = x - g.x;
                dx -= std::round(dx);
                if (dx * dx + (y - g.y) * (y - g.y) < g.r * g.r) {
                    ++inside;
                    break;
                }
            }
        }
        const double f = static_cast<double>(inside) / n;
        const double se = std::sqrt(f * (1.0 - f) / n);
        EXPECT_NEAR(union_area_in_box(m), f, 5.0 * se) << "seed " << seed;
    }
}

}  // namespace
}  // namespace droptort
