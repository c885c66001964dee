// The batch kernel behind simulate_droplets equals the scalar kernel (simulate_droplet) bit for
// bit, for every per-droplet result field, in every scene (exits at very different times,
// stuck droplets, blow-ups to NaN in some lanes only, side walls, brute force), for every lane
// width and instruction set this CPU runs, and for 1 or 2 threads.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "core/input_error.hpp"
#include "core/simulation.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every field of DropletResult that simulate_droplets fills, compared by bits.
void expect_identical(const DropletResult& batch, const DropletResult& scalar,
                      const std::string& where) {
    SCOPED_TRACE(where);
    EXPECT_EQ(batch.status, scalar.status);
    EXPECT_EQ(batch.reason, scalar.reason);
    EXPECT_EQ(bits(batch.x0), bits(scalar.x0));
    EXPECT_EQ(batch.steps, scalar.steps);
    EXPECT_EQ(bits(batch.sim_time), bits(scalar.sim_time));
    EXPECT_EQ(bits(batch.path_length), bits(scalar.path_length));
    EXPECT_EQ(bits(batch.tortuosity), bits(scalar.tortuosity));
    EXPECT_EQ(batch.touched_grains, scalar.touched_grains);
    EXPECT_EQ(batch.pressure_clamps, scalar.pressure_clamps);
    EXPECT_EQ(bits(batch.area_min), bits(scalar.area_min));
    EXPECT_EQ(bits(batch.area_max), bits(scalar.area_max));
    EXPECT_EQ(bits(batch.reference_area), bits(scalar.reference_area));
    // Empty unless the scene asks for a compact path (SimOptions::path_every).
    ASSERT_EQ(batch.path.size(), scalar.path.size());
    for (std::size_t k = 0; k < batch.path.size(); ++k) {
        EXPECT_EQ(bits(batch.path[k].t), bits(scalar.path[k].t)) << "path point " << k;
        EXPECT_EQ(bits(batch.path[k].x), bits(scalar.path[k].x)) << "path point " << k;
        EXPECT_EQ(bits(batch.path[k].y), bits(scalar.path[k].y)) << "path point " << k;
    }
    EXPECT_TRUE(batch.area.empty());
}

struct Scene {
    std::string name;
    Medium medium;
    SimParams params;
    std::vector<double> starts;
    SimOptions options;
};

std::vector<double> spread(int n, double lo, double hi) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i) x.push_back(lo + (hi - lo) * i / (n - 1));
    return x;
}

// Grains only over x in [0.1, 0.45]: droplets started there touch grains, the others fall free.
Medium left_half(const Medium& m) {
    Medium h = m;
    h.grains.clear();
    for (const Grain& g : m.grains)
        if (g.x > 0.1 && g.x < 0.45) h.grains.push_back(g);
    return h;
}

std::vector<Scene> scenes() {
    std::vector<Scene> s;
    {
        // Exits at very different times: a closed floor of grains under the left part at
        // y = 0.5 holds droplets (stuck, no progress) while the others cross the medium.
        Medium m = test::random_medium(0.8, 11, 0.03);
        for (int i = 0; i < 9; ++i) m.grains.push_back({0.03 + 0.04 * i, 0.5, 0.035});
        s.push_back({"mixed exits and a floor", m, SimParams{}, spread(37, 0.01, 0.99), {}});
    }
    s.push_back({"porosity 0.7, r = 0.05",
                 test::random_medium(0.7, 1),
                 SimParams{},
                 spread(24, 0.02, 0.98),
                 {}});
    s.push_back({"porosity 0.6, r = 0.02",
                 test::random_medium(0.6, 4, 0.02),
                 SimParams{},
                 spread(20, 0.03, 0.97),
                 {}});
    {
        SimParams p;
        p.k_pen = 1e200;  // contact blows the ring up to infinities and NaN
        s.push_back({"NaN blow-up in some lanes",
                     left_half(test::random_medium(0.7, 1)),
                     p,
                     spread(20, 0.025, 0.975),
                     {}});
    }
    {
        SimParams p;
        p.k_pen = 1e30;  // contact blows the area past blowup_area, finite
        s.push_back({"area blow-up in some lanes",
                     left_half(test::random_medium(0.7, 1)),
                     p,
                     spread(12, 0.025, 0.975),
                     {}});
    }
    {
        SimParams p;
        p.max_time = 0.02;  // most droplets reach the time cap inside the medium
        p.path_sample_interval = 7;
        SimOptions o;
        o.measure_area_ratio = true;
        s.push_back({"time cap, sampled path, S0", test::random_medium(0.6, 2), p,
                     spread(10, 0.05, 0.95), o});
    }
    {
        Medium m = test::random_medium(0.7, 5);
        m.domain.periodic_x = false;
        for (Grain& g : m.grains) g.x = std::clamp(g.x, g.r, 1.0 - g.r);
        s.push_back({"side walls", m, SimParams{}, spread(10, 0.0, 1.0), {}});
    }
    {
        SimOptions o;
        o.broadphase = Broadphase::brute_force;
        s.push_back(
            {"brute force", test::random_medium(0.65, 7), SimParams{}, spread(9, 0.1, 0.9), o});
    }
    {
        SimParams p;
        p.np = 13;  // an odd ring: lanes do not line up with points
        p.nRT = 1e-6;
        p.area_clamp = 0.5;  // crushed below the clamp: pressure_clamps counts
        s.push_back(
            {"np = 13, clamped pressure", test::random_medium(0.6, 2), p, spread(9, 0.1, 0.9), {}});
    }
    {
        SimParams p;
        p.np = 40;  // more points than the collisions' rows at once (kRowsAtOnce): two chunks
        s.push_back({"np = 40", test::random_medium(0.6, 3, 0.03), p, spread(8, 0.1, 0.9), {}});
    }
    s.push_back({"no grains", Medium{}, SimParams{}, spread(9, 0.1, 0.9), {}});
    {
        // A lattice of tiny grains, 0.01 apart in a band: a droplet's box holds far more
        // grain images than the kernel's per-lane prefilter list (kNeighbourCap), which then
        // narrows its margin and, still too many, falls back to resolving every point. Sparse
        // grains above the band exercise the ordinary lists in the same runs.
        Medium m;
        for (int i = 0; i < 100; ++i)
            for (int j = 0; j < 5; ++j) m.grains.push_back({0.005 + 0.01 * i, 0.3 + 0.01 * j, 0.004});
        for (int i = 0; i < 10; ++i) m.grains.push_back({0.05 + 0.1 * i, 0.7, 0.03});
        s.push_back({"dense tiny grains", m, SimParams{}, spread(9, 0.02, 0.98), {}});
    }
    return s;
}

std::vector<DropletResult> scalar_results(const Scene& sc) {
    SimParams p = sc.params;
    SimOptions o = sc.options;
    if (o.measure_area_ratio) o.reference_area = equilibrium_area(p);
    const GrainGrid grid = build_grain_grid(sc.medium);
    std::vector<DropletResult> r;
    for (double x0 : sc.starts) r.push_back(simulate_droplet(sc.medium, grid, p, x0, o));
    return r;
}

std::vector<SimdIsa> supported_isas() {
    std::vector<SimdIsa> v;
    for (SimdIsa isa : {SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512})
        if (simd_isa_supported(isa)) v.push_back(isa);
    return v;
}

// The batch kernel's results for scene sc, on every instruction set the CPU has and the given
// lane widths, against the scalar kernel's 'ref'.
void expect_batch_equals_scalar(const Scene& sc, const std::vector<DropletResult>& ref,
                                std::initializer_list<int> widths, const std::string& label) {
    for (SimdIsa isa : supported_isas()) {
        for (int lanes : widths) {
            SimOptions o = sc.options;
            o.simd = isa;
            o.lanes = lanes;
            const auto got = simulate_droplets(sc.medium, sc.params, sc.starts, o);
            ASSERT_EQ(got.size(), ref.size());
            for (std::size_t i = 0; i < ref.size(); ++i)
                expect_identical(got[i], ref[i],
                                 sc.name + label + ", " + to_string(isa) + ", " + std::to_string(lanes) +
                                     " lanes, x0 = " + std::to_string(sc.starts[i]));
        }
    }
}

TEST(BatchKernel, EveryResultEqualsTheScalarKernelBitForBit) {
    for (const Scene& sc : scenes()) expect_batch_equals_scalar(sc, scalar_results(sc), {8, 16, 32}, "");
}

TEST(BatchKernel, CompactPathsEqualTheScalarKernelBitForBit) {
    // Every scene with a compact path every 7 steps (every 1 in one scene): the points, and
    // every other field, equal the scalar kernel's, also where lanes fail or are compacted.
    for (const Scene& base : scenes()) {
        Scene sc = base;
        sc.options.path_every = sc.name == "side walls" ? 1 : 7;
        const std::vector<DropletResult> ref = scalar_results(sc);
        for (const DropletResult& r : ref) {
            ASSERT_GE(r.path.size(), 2u) << sc.name;
            EXPECT_EQ(r.path.front().t, 0.0);
            EXPECT_EQ(bits(r.path.back().t), bits(static_cast<double>(r.steps) * sc.params.dt)) << sc.name;
            EXPECT_LE(r.path.size(), static_cast<std::size_t>(r.steps / sc.options.path_every + 2)) << sc.name;
        }
        expect_batch_equals_scalar(sc, ref, {8, 32}, ", compact path");
    }
}

TEST(BatchKernel, ScenesCoverWhatTheyClaim) {
    // The comparison above is only as good as its scenes: check they reach every ending.
    std::set<std::string> reasons;
    for (const Scene& sc : scenes()) {
        const std::vector<DropletResult> r = scalar_results(sc);
        for (const DropletResult& d : r) reasons.insert(d.reason.substr(0, d.reason.find(' ')));
        auto count = [&](Status st, const char* reason) {
            return std::count_if(r.begin(), r.end(), [&](const DropletResult& d) {
                return d.status == st && d.reason.starts_with(reason);
            });
        };
        if (sc.name == "mixed exits and a floor") {
            // stuck on the floor and exited, at very different times, in one block
            EXPECT_GT(count(Status::stuck, "no progress"), 0);
            EXPECT_GT(count(Status::exited, ""), 0);
            const auto [lo, hi] = std::minmax_element(
                r.begin(), r.end(),
                [](const DropletResult& a, const DropletResult& b) { return a.steps < b.steps; });
            EXPECT_GT(hi->steps, 2 * lo->steps);
        }
        if (sc.name == "NaN blow-up in some lanes") {
            EXPECT_GT(count(Status::failed, "non-finite"), 0);
            EXPECT_GT(count(Status::exited, ""), 0);
        }
        if (sc.name == "area blow-up in some lanes") {
            EXPECT_GT(count(Status::failed, "blow-up"), 0);
            EXPECT_GT(count(Status::exited, ""), 0);
        }
        if (sc.name == "time cap, sampled path, S0") {
            EXPECT_GT(count(Status::stuck, "time cap"), 0);
        }
        if (sc.name == "np = 40") {
            for (const DropletResult& d : r) EXPECT_FALSE(d.touched_grains.empty()) << d.x0;
        }
        if (sc.name == "np = 13, clamped pressure") {
            for (const DropletResult& d : r) EXPECT_GT(d.pressure_clamps, 0);
        }
        if (sc.name == "dense tiny grains") {
            // a droplet (2 R0 across at least) meets more lattice grains than a list holds
            const double side = 2.0 * sc.params.R0;
            EXPECT_GT(side * side / (0.01 * 0.01), 32.0);
            for (const DropletResult& d : r) EXPECT_GT(d.touched_grains.size(), 10u) << d.x0;
        }
    }
    for (const char* reason : {"", "non-finite", "blow-up:", "no", "time"})
        EXPECT_TRUE(reasons.count(reason)) << reason;
}

TEST(BatchKernel, ThreadCountAndLaneWidthDoNotChangeAnyResult) {
    // 300 starts (160 in the sanitizer suite, at a tenth of the speed): several blocks per call
    // at every lane width (a block holds 4 starts per lane: 128 at 32 lanes), lanes refilled
    // many times, blocks compacted.
#ifdef DROPTORT_SANITIZED
    constexpr int kStarts = 160;
#else
    constexpr int kStarts = 300;
#endif
    const Medium m = test::random_medium(0.7, 3, 0.03);
    std::vector<double> x0 = spread(kStarts, 0.001, 0.999);
    std::vector<std::vector<DropletResult>> runs;
    for (int threads : {1, 2}) {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
        for (int lanes : {8, 16, 32}) {
            SimOptions o;
            o.lanes = lanes;
            runs.push_back(simulate_droplets(m, SimParams{}, x0, o));
        }
    }
    for (std::size_t k = 1; k < runs.size(); ++k)
        for (std::size_t i = 0; i < x0.size(); ++i)
            expect_identical(runs[k][i], runs[0][i],
                             "run " + std::to_string(k) + ", start " + std::to_string(i));
    // and a sample of them against the scalar kernel
    const GrainGrid grid = build_grain_grid(m);
    for (std::size_t i = 0; i < x0.size(); i += 37)
        expect_identical(runs[0][i], simulate_droplet(m, grid, SimParams{}, x0[i]),
                         "scalar, start " + std::to_string(i));
}

TEST(BatchKernel, OneAndTwoDropletsInABlockOfIdleLanes) {
    // Forced onto the batch kernel (lanes set), a block of 8 lanes with 1 or 2 live droplets;
    // with lanes = 0 so few starts run on the scalar kernel. Same bits either way.
    const Medium m = test::random_medium(0.7, 2);
    const GrainGrid grid = build_grain_grid(m);
    const std::vector<std::vector<double>> starts = {{0.4}, {0.2, 0.8}};
    for (const std::vector<double>& x0 : starts) {
        for (int lanes : {0, 8, 32}) {
            SimOptions o;
            o.lanes = lanes;
            const auto got = simulate_droplets(m, SimParams{}, x0, o);
            for (std::size_t i = 0; i < x0.size(); ++i)
                expect_identical(got[i], simulate_droplet(m, grid, SimParams{}, x0[i]),
                                 std::to_string(x0.size()) + " starts, " + std::to_string(lanes) +
                                     " lanes");
        }
    }
}

TEST(BatchKernel, RecordingsTakeTheScalarPath) {
    const Medium m = test::random_medium(0.7, 1);
    SimOptions o;
    o.record_path = true;
    o.record_area_every = 10;
    const std::vector<double> x0 = {0.3, 0.6};
    const auto got = simulate_droplets(m, SimParams{}, x0, o);
    const GrainGrid grid = build_grain_grid(m);
    for (std::size_t i = 0; i < x0.size(); ++i) {
        const DropletResult ref = simulate_droplet(m, grid, SimParams{}, x0[i], o);
        ASSERT_FALSE(got[i].path.empty());
        EXPECT_EQ(got[i].path.size(), ref.path.size());
        EXPECT_EQ(bits(got[i].path.back().x), bits(ref.path.back().x));
        EXPECT_EQ(got[i].area.size(), ref.area.size());
        EXPECT_EQ(got[i].ring_x, ref.ring_x);
        EXPECT_EQ(bits(got[i].path_length), bits(ref.path_length));
    }
}

// ---- Pooled groups (simulate_droplet_groups) ----

// Scenes of the default parameters, pooled into one call: every droplet equals the scalar
// kernel's, with and without compact paths, on 1 and 2 threads and every lane width.
// The sanitizer suite (at about a tenth of the speed) pools on two threads at 8 and 32 lanes only.
#ifdef DROPTORT_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

TEST(BatchKernel, PooledGroupsEqualTheScalarKernelBitForBit) {
    std::vector<Scene> pooled;
    for (const Scene& sc : scenes())
        if (sc.params.np == SimParams{}.np && sc.params.k_pen == SimParams{}.k_pen &&
            sc.params.max_time == SimParams{}.max_time && sc.options.broadphase == Broadphase::grid)
            pooled.push_back(sc);
    ASSERT_GE(pooled.size(), 5u);
    for (int every : {0, 7}) {
        std::vector<std::vector<DropletResult>> ref;
        for (Scene sc : pooled) {
            sc.options.path_every = every;
            ref.push_back(scalar_results(sc));
        }
        for (int threads : {1, 2}) {
            if (kSanitized && threads == 1) continue;  // two threads: the splits too
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
            for (int lanes : {8, 16, 32}) {
                if (kSanitized && lanes == 16) continue;  // every width's kernel: the test above
                std::vector<DropletGroup> groups;
                for (const Scene& sc : pooled) groups.push_back({&sc.medium, sc.starts, {}});
                SimOptions o;
                o.lanes = lanes;
                o.path_every = every;
                DropletPoolStats stats;
                const auto got = simulate_droplet_groups(groups, SimParams{}, o, &stats);
                ASSERT_EQ(got.size(), pooled.size());
                for (std::size_t g = 0; g < got.size(); ++g) {
                    EXPECT_EQ(got[g].decided_at, -1);
                    ASSERT_EQ(got[g].drops.size(), ref[g].size());
                    for (std::size_t i = 0; i < ref[g].size(); ++i) {
                        EXPECT_EQ(got[g].ended[i], 1);
                        expect_identical(got[g].drops[i], ref[g][i],
                                         pooled[g].name + ", pooled, " + std::to_string(threads) + " threads, " +
                                             std::to_string(lanes) + " lanes, path every " + std::to_string(every) +
                                             ", start " + std::to_string(i));
                    }
                }
                EXPECT_EQ(stats.droplets_cut, 0);
                EXPECT_GE(stats.lane_steps, stats.droplet_steps);
            }
        }
    }
}

TEST(BatchKernel, APooledGroupSplitsOverIdleThreadsWithTheSameBits) {
    // One group alone on 2 threads: its block hands half of its droplets to the idle thread
    // (again and again as they end), and each droplet still has the scalar kernel's bits.
    const Medium m = test::random_medium(0.7, 3, 0.03);
    const std::vector<double> x0 = spread(40, 0.01, 0.99);
    const GrainGrid grid = build_grain_grid(m);
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    const DropletGroup g{&m, x0, {}};
    DropletPoolStats stats;
    const auto got = simulate_droplet_groups(std::span<const DropletGroup>(&g, 1), SimParams{}, SimOptions{}, &stats);
    for (std::size_t i = 0; i < x0.size(); ++i)
        expect_identical(got[0].drops[i], simulate_droplet(m, grid, SimParams{}, x0[i]), "start " + std::to_string(i));
    if (tbb::this_task_arena::max_concurrency() >= 2) {
        EXPECT_GT(stats.splits, 0);
    }
}

// The step a stop rule decides at, computed from every droplet's full result: the first step
// by which the droplets ended within it meet the rule.
long expected_decision(const std::vector<DropletResult>& full, const DropletGroupStop& rule) {
    std::vector<long> steps;
    for (const DropletResult& d : full) steps.push_back(d.steps);
    std::sort(steps.begin(), steps.end());
    for (long s : steps) {
        int stuck = 0, failed = 0;
        for (const DropletResult& d : full) {
            if (d.steps > s) continue;
            stuck += d.status == Status::stuck;
            failed += d.status == Status::failed;
        }
        if ((rule.failed && failed > 0) || (rule.stuck > 0 && stuck >= rule.stuck)) return s;
    }
    return -1;
}

TEST(BatchKernel, AStopRuleDecidesAtTheSameStepWhateverTheSchedule) {
    // A floor that holds some droplets (stuck) and grains that blow others up (failed), more
    // starts than lanes (refills: droplets at different steps when the rule holds), 1 and 2
    // threads, every lane width: the decision's step and the droplets that ended by it are
    // the same, each with the scalar kernel's bits, and droplets are dropped at it.
    const std::vector<std::pair<std::string, DropletGroupStop>> cases = {
        {"mixed exits and a floor", {3, false}},   {"mixed exits and a floor", {2, true}},
        {"NaN blow-up in some lanes", {0, true}},  {"area blow-up in some lanes", {1, true}},
        {"time cap, sampled path, S0", {2, false}}};
    for (const Scene& sc : scenes()) {
        for (const auto& [name, rule] : cases) {
            if (name != sc.name) continue;
            const std::vector<DropletResult> full = scalar_results(sc);
            const long want = expected_decision(full, rule);
            ASSERT_GT(want, 0) << sc.name;
            long cut = 0;
            for (int threads : {1, 2}) {
                tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
                for (int lanes : {8, 16, 32}) {
                    SimOptions o = sc.options;
                    o.lanes = lanes;
                    const DropletGroup g{&sc.medium, sc.starts, rule};
                    DropletPoolStats stats;
                    const auto got = simulate_droplet_groups(std::span<const DropletGroup>(&g, 1), sc.params, o, &stats);
                    const std::string where = sc.name + ", rule " + std::to_string(rule.stuck) + "/" +
                                              std::to_string(rule.failed) + ", " + std::to_string(threads) +
                                              " threads, " + std::to_string(lanes) + " lanes";
                    EXPECT_EQ(got[0].decided_at, want) << where;
                    for (std::size_t i = 0; i < full.size(); ++i) {
                        const bool ended = want < 0 || full[i].steps <= want;
                        EXPECT_EQ(got[0].ended[i], ended ? 1 : 0) << where << ", start " << i;
                        if (ended) expect_identical(got[0].drops[i], full[i], where + ", start " + std::to_string(i));
                    }
                    cut += stats.droplets_cut;
                }
            }
            // Droplets that run past the decision are dropped there (not all: one that ended
            // before the decision was known is simply left out).
            if (std::any_of(full.begin(), full.end(), [&](const DropletResult& d) { return d.steps > want; })) {
                EXPECT_GT(cut, 0) << sc.name;
            }
        }
    }
}

TEST(BatchKernel, SmallGroupsOfDifferentMediaShareBlocksWithTheSameBits) {
    // Six layouts of one medium, every grain moved a little (a search's batch: the same grain
    // count and grid geometry), five starts each: too few to fill a block, so the groups share
    // blocks, each lane reading its own droplet's medium. Some groups have stop rules. Every
    // droplet that ends has the scalar kernel's bits, and every decision is the one its own
    // droplets give, on 1 and 2 threads and every lane width; a group with a block's worth of
    // starts keeps its blocks to itself.
    const Medium base = test::random_medium(0.55, 5, 0.04);
    std::vector<Medium> media;
    for (int k = 0; k < 6; ++k) {
        Medium m = base;
        for (std::size_t i = 0; i < m.grains.size(); ++i) {
            m.grains[i].x += 0.004 * std::sin(1.7 * static_cast<double>(i) + k);
            m.grains[i].y = std::clamp(m.grains[i].y + 0.004 * std::cos(2.3 * static_cast<double>(i) + k), 0.0, 1.0);
        }
        media.push_back(std::move(m));
    }
    const std::vector<double> x0 = spread(5, 0.1, 0.9);
    const std::vector<DropletGroupStop> rules = {{}, {1, false}, {}, {2, true}, {1, true}, {}};
    std::vector<std::vector<DropletResult>> full;
    for (const Medium& m : media) {
        const GrainGrid grid = build_grain_grid(m);
        std::vector<DropletResult> r;
        for (double x : x0) r.push_back(simulate_droplet(m, grid, SimParams{}, x));
        full.push_back(std::move(r));
    }
    for (int threads : {1, 2}) {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
        for (int lanes : {8, 16, 32}) {
            if (kSanitized && lanes == 16) continue;
            std::vector<DropletGroup> groups;
            for (std::size_t g = 0; g < media.size(); ++g) groups.push_back({&media[g], x0, rules[g]});
            SimOptions o;
            o.lanes = lanes;
            DropletPoolStats stats;
            const auto got = simulate_droplet_groups(groups, SimParams{}, o, &stats);
            EXPECT_EQ(stats.groups_shared, 6) << lanes << " lanes";
            for (std::size_t g = 0; g < media.size(); ++g) {
                const long want = expected_decision(full[g], rules[g]);
                const std::string where = "layout " + std::to_string(g) + ", " + std::to_string(threads) +
                                          " threads, " + std::to_string(lanes) + " lanes";
                EXPECT_EQ(got[g].decided_at, want) << where;
                for (std::size_t i = 0; i < x0.size(); ++i) {
                    const bool ended = want < 0 || full[g][i].steps <= want;
                    EXPECT_EQ(got[g].ended[i], ended ? 1 : 0) << where << ", start " << i;
                    if (ended) expect_identical(got[g].drops[i], full[g][i], where + ", start " + std::to_string(i));
                }
            }
        }
    }
    // A group that fills a block of the widest lanes runs in blocks of its own.
    const std::vector<double> many = spread(40, 0.05, 0.95);
    std::vector<DropletGroup> big = {{&media[0], many, {}}, {&media[1], x0, {}}};
    DropletPoolStats stats;
    simulate_droplet_groups(big, SimParams{}, SimOptions{}, &stats);
    EXPECT_EQ(stats.groups_shared, 0);
}

TEST(BatchKernel, BadOptionsAreInputErrors) {
    const Medium m = test::random_medium(0.7, 1);
    const std::vector<double> x0 = {0.5};
    SimOptions o;
    o.lanes = 12;
    EXPECT_THROW(simulate_droplets(m, SimParams{}, x0, o), InputError);
    o.lanes = 0;
    o.path_every = -1;
    EXPECT_THROW(simulate_droplets(m, SimParams{}, x0, o), InputError);
    o.path_every = 0;
    for (SimdIsa isa : {SimdIsa::avx2, SimdIsa::avx512}) {
        if (simd_isa_supported(isa)) continue;
        o.simd = isa;
        EXPECT_THROW(simulate_droplets(m, SimParams{}, x0, o), InputError);
    }
    EXPECT_TRUE(simulate_droplets(m, SimParams{}, std::vector<double>{}, SimOptions{}).empty());
}

}  // namespace
}  // namespace droptort
