// A simulation without recordings allocates nothing per step: the allocation count of a run
// does not grow with its number of steps. Its own executable, because it replaces the
// global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/simulation.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
// The replaced operator new allocates with malloc, so free is the matching release; GCC
// cannot see that through the replacement and warns.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace droptort {
namespace {

long allocations_of(const Medium& m, const GrainGrid& grid, const SimParams& p, long& steps) {
    const long before = g_allocations.load();
    const DropletResult r = simulate_droplet(m, grid, p, 0.5);
    steps = r.steps;
    return g_allocations.load() - before;
}

TEST(Allocations, NonePerStep) {
    // A droplet resting on a closed floor of grains: the stuck window sets the run length.
    Medium m;
    for (int i = 0; i < 20; ++i) m.grains.push_back({0.05 * i, 0.5, 0.04});
    const GrainGrid grid = build_grain_grid(m);
    SimParams short_run, long_run;
    short_run.stuck_window = 0.05;
    long_run.stuck_window = 0.5;
    long short_steps = 0, long_steps = 0;
    const long a = allocations_of(m, grid, short_run, short_steps);
    const long b = allocations_of(m, grid, long_run, long_steps);
    ASSERT_GT(long_steps, short_steps + 10000);
    EXPECT_EQ(a, b) << short_steps << " steps vs " << long_steps << " steps";
    EXPECT_GT(a, 0);  // the counter is live: the run's start-up allocates
}

TEST(Allocations, NonePerStepInTheBatchKernel) {
    // The same for simulate_droplets: the batch kernel allocates per block and per droplet
    // (its start), never per step.
    Medium m;
    for (int i = 0; i < 20; ++i) m.grains.push_back({0.05 * i, 0.5, 0.04});
    SimParams short_run, long_run;
    short_run.stuck_window = 0.05;
    long_run.stuck_window = 0.5;
    const std::vector<double> x0 = {0.2, 0.5, 0.7};
    auto count = [&](const SimParams& p, long& steps) {
        const long before = g_allocations.load();
        const std::vector<DropletResult> r = simulate_droplets(m, p, x0);
        const long n = g_allocations.load() - before;
        steps = r[1].steps;
        return n;
    };
    long warm = 0, short_steps = 0, long_steps = 0;
    count(short_run, warm);  // the thread pool's first use allocates
    const long a = count(short_run, short_steps);
    const long b = count(long_run, long_steps);
    ASSERT_GT(long_steps, short_steps + 10000);
    EXPECT_EQ(a, b) << short_steps << " steps vs " << long_steps << " steps";
    EXPECT_GT(a, 0);
}

}  // namespace
}  // namespace droptort
