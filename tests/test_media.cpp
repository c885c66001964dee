// Media generators: Boolean-model porosity statistics, the non-overlapping gap, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/input_error.hpp"
#include "core/media_generators.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

TEST(Media, OverlappingPorosityMatchesTheBooleanModelOver50Seeds) {
    MediumSpec s;
    s.porosity = 0.7;
    s.radius = 0.05;
    const int n = grain_count_for(s);
    const double expected = std::exp(-n * std::numbers::pi * 0.05 * 0.05);
    double sum = 0.0, sum2 = 0.0;
    const int seeds = 50;
    for (int k = 0; k < seeds; ++k) {
        s.seed = 1000 + k;
        const Medium m = generate_medium(s);
        ASSERT_EQ(static_cast<int>(m.grains.size()), n);
        EXPECT_DOUBLE_EQ(m.generator.nominal_porosity, expected);
        sum += m.porosity;
        sum2 += m.porosity * m.porosity;
    }
    const double mean = sum / seeds;
    const double sd = std::sqrt((sum2 - seeds * mean * mean) / (seeds - 1));
    EXPECT_NEAR(mean, expected, 3.0 * sd / std::sqrt(seeds));
    EXPECT_GT(sd, 0.0);
}

TEST(Media, GrainCountForTargetPorosity) {
    MediumSpec s;
    s.porosity = 0.7;
    s.radius = 0.05;
    EXPECT_EQ(grain_count_for(s), 45);  // round(-ln 0.7 / (pi 0.05^2))
    s.radius = 0.02;
    EXPECT_EQ(grain_count_for(s), 284);
    s.overlapping = false;
    s.radius = 0.05;
    EXPECT_EQ(grain_count_for(s), 38);  // round(0.3 / (pi 0.05^2))
}

TEST(Media, NonOverlappingKeepsTheMinimumGap) {
    for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
        const Medium m = test::random_medium(0.79, seed, 0.05, false);
        ASSERT_FALSE(m.grains.empty());
        double closest = INFINITY;
        for (std::size_t i = 0; i < m.grains.size(); ++i)
            for (std::size_t j = i + 1; j < m.grains.size(); ++j) {
                const Grain &a = m.grains[i], &b = m.grains[j];
                double dx = a.x - b.x;
                dx -= std::round(dx);
                closest = std::min(closest, std::hypot(dx, a.y - b.y) - a.r - b.r);
            }
        EXPECT_GE(closest, 0.13 * 0.05) << "seed " << seed;
        // Porosity near nominal (grains poking out of the box make it a little larger).
        EXPECT_NEAR(m.porosity, 0.79, 0.03);
    }
}

TEST(Media, UnreachableNonOverlappingPorosityFailsClearly) {
    MediumSpec s;
    s.overlapping = false;
    s.porosity = 0.3;  // coverage 0.7: beyond the jamming limit of random sequential addition
    s.max_attempts_per_grain = 20000;
    try {
        generate_medium(s);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "porosity");
        EXPECT_NE(std::string(e.what()).find("cannot reach porosity 0.3"), std::string::npos) << e.what();
    }
}

TEST(Media, RadiusRangeAndGrainCount) {
    MediumSpec s;
    s.grain_count = 60;
    s.radius = 0.02;
    s.radius_max = 0.06;
    const Medium m = generate_medium(s);
    ASSERT_EQ(m.grains.size(), 60u);
    double lo = 1, hi = 0;
    for (const Grain& g : m.grains) {
        lo = std::min(lo, g.r);
        hi = std::max(hi, g.r);
        EXPECT_GE(g.x, 0.0);
        EXPECT_LE(g.x, 1.0);
        EXPECT_GE(g.y, 0.0);
        EXPECT_LE(g.y, 1.0);
    }
    EXPECT_GE(lo, 0.02);
    EXPECT_LE(hi, 0.06);
    EXPECT_GT(hi - lo, 0.02);  // really spread over the range
}

TEST(Media, SeedDeterminesTheMedium) {
    const Medium a = test::random_medium(0.7, 11), b = test::random_medium(0.7, 11);
    const Medium c = test::random_medium(0.7, 12);
    ASSERT_EQ(a.grains.size(), b.grains.size());
    for (std::size_t i = 0; i < a.grains.size(); ++i) {
        EXPECT_EQ(a.grains[i].x, b.grains[i].x);
        EXPECT_EQ(a.grains[i].y, b.grains[i].y);
    }
    EXPECT_NE(a.grains[0].x, c.grains[0].x);
}

TEST(Media, BadSpecsNameTheField) {
    MediumSpec s;
    s.radius = -0.1;
    EXPECT_THROW(
        {
            try {
                s.validate();
            } catch (const InputError& e) {
                EXPECT_EQ(e.field(), "radius");
                throw;
            }
        },
        InputError);
    s = MediumSpec{};
    s.porosity = 1.0;
    EXPECT_THROW(s.validate(), InputError);
}

}  // namespace
}  // namespace droptort
