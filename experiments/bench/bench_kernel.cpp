// droptort_bench: cost of the simulation kernel per point-step (not part of ctest).
//   build/release/experiments/bench/droptort_bench --benchmark_counters_tabular=true
// Media: overlapping discs at porosity 0.7, r = 0.05 (about 45 grains) and r = 0.02 (about 284).
// BM_kernel_* / BM_bruteforce_*: the scalar kernel, one droplet at a time (simulate_droplet).
// BM_batch_*/threads:N: the batch kernel behind simulate_droplets, 200 starts per call (one
// medium's droplets in the paper's sweep), on N TBB threads; wall time, so with 2 threads
// ns_per_point_step is the cost per point-step of the pair of cores.
// BM_divider: the floor under the kernel's divider-bound work, a square root and a division per
// lane (the constraint's s = 0.5 - h / sqrt(len2)) on 16 independent AVX-512 vectors of 8
// doubles, so that the divider's throughput and not its latency bounds it: ns_per_lane is the
// time of one lane's square root and division at that rate. A step takes constraint_passes such
// pairs per point (the constraints) and one more, plus a division, for the springs' forces.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/grain_grid.hpp"
#include "core/media_generators.hpp"
#include "core/simd_isa.hpp"
#include "core/simulation.hpp"

namespace {

using namespace droptort;

Medium bench_medium(double radius) {
    MediumSpec s;
    s.porosity = 0.7;
    s.radius = radius;
    s.seed = 1;
    return generate_medium(s);
}

// One droplet per iteration from a cycle of 16 starts, through the grid or brute force.
void run(benchmark::State& state, double radius, Broadphase mode) {
    const Medium m = bench_medium(radius);
    const GrainGrid grid = build_grain_grid(m);
    const SimParams p;
    SimOptions opt;
    opt.broadphase = mode;
    double point_steps = 0.0, droplets = 0.0;
    int k = 0;
    for (auto _ : state) {
        const double x0 = 0.05 + 0.9 * (k++ % 16) / 16.0;
        const DropletResult r = simulate_droplet(m, grid, p, x0, opt);
        benchmark::DoNotOptimize(r.tortuosity);
        point_steps += static_cast<double>(r.steps) * p.np;
        droplets += 1.0;
    }
    state.counters["grains"] = static_cast<double>(m.grains.size());
    state.counters["ns_per_point_step"] =
        benchmark::Counter(point_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["droplets_per_s"] = benchmark::Counter(droplets, benchmark::Counter::kIsRate);
}

// simulate_droplets over 200 distinct starts per iteration, on state.range(0) threads.
void run_batch(benchmark::State& state, double radius) {
    const Medium m = bench_medium(radius);
    const SimParams p;
    const int threads = static_cast<int>(state.range(0));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    std::vector<double> x0;
    for (int k = 0; k < 200; ++k) x0.push_back(0.05 + 0.9 * k / 200.0);
    double point_steps = 0.0, droplets = 0.0;
    for (auto _ : state) {
        const std::vector<DropletResult> r = simulate_droplets(m, p, x0);
        for (const DropletResult& d : r) point_steps += static_cast<double>(d.steps) * p.np;
        droplets += static_cast<double>(r.size());
        benchmark::DoNotOptimize(r.data());
    }
    state.SetLabel(std::string(to_string(best_simd_isa())) + ", " +
                   std::to_string(default_lanes(best_simd_isa())) + " lanes");
    state.counters["grains"] = static_cast<double>(m.grains.size());
    state.counters["ns_per_point_step"] =
        benchmark::Counter(point_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["droplets_per_s"] = benchmark::Counter(droplets, benchmark::Counter::kIsRate);
}

constexpr int kDividerLanes = 16 * 8;

// 512-bit vectors as the AVX-512 kernel's (-mprefer-vector-width=512); clang takes no width in
// the attribute, and its figure is not the one measured (the release build is GCC's).
#if defined(__clang__)
#define DROPTORT_BENCH_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl")))
#else
#define DROPTORT_BENCH_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")))
#endif

// Each lane's chain goes through out[i], so the loop cannot be folded away; the 1e-300 keeps the
// argument where it starts.
DROPTORT_BENCH_AVX512 void divide_rounds(
    double* __restrict out, const double* __restrict a, const double* __restrict h, int rounds) {
    for (int r = 0; r < rounds; ++r) {
#pragma omp simd
        for (int i = 0; i < kDividerLanes; ++i) out[i] += h[i] / std::sqrt(a[i] + out[i] * 1e-300);
    }
}

void BM_divider(benchmark::State& state) {
    if (!simd_isa_supported(SimdIsa::avx512)) {  // the attribute's F, DQ and VL, as the kernel needs
        state.SkipWithError("needs a CPU with AVX-512");
        return;
    }
    alignas(64) double a[kDividerLanes], h[kDividerLanes], out[kDividerLanes];
    for (int i = 0; i < kDividerLanes; ++i) {
        a[i] = 1e-4 * (1 + i % 7);
        h[i] = 5e-3;
        out[i] = 0.0;
    }
    constexpr int rounds = 10000;
    double lanes = 0.0;
    for (auto _ : state) {
        divide_rounds(out, a, h, rounds);
        benchmark::DoNotOptimize(out);
        lanes += static_cast<double>(rounds) * kDividerLanes;
    }
    state.counters["ns_per_lane"] =
        benchmark::Counter(lanes * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_kernel_45(benchmark::State& s) { run(s, 0.05, Broadphase::grid); }
void BM_kernel_284(benchmark::State& s) { run(s, 0.02, Broadphase::grid); }
void BM_bruteforce_45(benchmark::State& s) { run(s, 0.05, Broadphase::brute_force); }
void BM_bruteforce_284(benchmark::State& s) { run(s, 0.02, Broadphase::brute_force); }

void BM_batch_45(benchmark::State& s) { run_batch(s, 0.05); }
void BM_batch_284(benchmark::State& s) { run_batch(s, 0.02); }

BENCHMARK(BM_divider)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_kernel_45)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_kernel_284)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_bruteforce_45)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_bruteforce_284)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_batch_45)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();
BENCHMARK(BM_batch_284)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
