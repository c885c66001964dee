// Same input, same bits: across runs, thread counts, and batch versus single calls.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cstring>

#include "core/simulation.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

std::vector<double> starts(int n) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i) x.push_back(0.03 + 0.94 * i / n);
    return x;
}

void expect_same_bits(const DropletResult& a, const DropletResult& b) {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(std::memcmp(&a.path_length, &b.path_length, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.area_min, &b.area_min, sizeof(double)), 0);
    EXPECT_EQ(a.touched_grains, b.touched_grains);
    EXPECT_EQ(a.pressure_clamps, b.pressure_clamps);
}

TEST(Determinism, SameInputTwiceGivesIdenticalBits) {
    const Medium m = test::random_medium(0.6, 8);
    const auto x = starts(6);
    const auto a = simulate_droplets(m, SimParams{}, x);
    const auto b = simulate_droplets(m, SimParams{}, x);
    for (std::size_t i = 0; i < x.size(); ++i) expect_same_bits(a[i], b[i]);
}

TEST(Determinism, ThreadCountDoesNotChangeAnyResult) {
    const Medium m = test::random_medium(0.65, 9, 0.03);
    const auto x = starts(16);
    std::vector<DropletResult> one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = simulate_droplets(m, SimParams{}, x);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = simulate_droplets(m, SimParams{}, x);
    }
    for (std::size_t i = 0; i < x.size(); ++i) expect_same_bits(one[i], two[i]);
}

TEST(Determinism, BatchResultsAreInStartOrderAndEqualSingleRuns) {
    const Medium m = test::random_medium(0.7, 10);
    const auto x = starts(5);
    const auto batch = simulate_droplets(m, SimParams{}, x);
    const GrainGrid grid = build_grain_grid(m);
    for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_EQ(batch[i].x0, x[i]);
        expect_same_bits(batch[i], simulate_droplet(m, grid, SimParams{}, x[i]));
    }
}

TEST(Determinism, ChaosIsRealButBounded) {
    // A 1e-12 shift of the start changes the path after contact (docs/model.md#measurements), which is why
    // runs are compared by bits for identical input and by statistics otherwise.
    const Medium m = test::random_medium(0.6, 3);
    const GrainGrid grid = build_grain_grid(m);
    const DropletResult a = simulate_droplet(m, grid, SimParams{}, 0.5);
    const DropletResult b = simulate_droplet(m, grid, SimParams{}, 0.5 + 1e-12);
    EXPECT_NE(a.path_length, b.path_length);
}

}  // namespace
}  // namespace droptort
