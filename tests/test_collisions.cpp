// Droplet-grain contact: projection, the channel and lone-grain scenes, stuck detection,
// the grid broadphase against brute force, and failure reporting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/droplet.hpp"
#include "core/forces.hpp"
#include "core/integrator.hpp"
#include "core/simulation.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

// Deepest penetration of any point into any grain (minimal image in x), relative to r.
double max_relative_depth(const Medium& m, const Droplet& d) {
    double worst = 0.0;
    const double W = m.domain.width;
    for (int i = 0; i < d.n(); ++i) {
        for (const Grain& g : m.grains) {
            double dx = d.x[i] - g.x;
            if (m.domain.periodic_x) dx -= W * std::round(dx / W);
            const double dist = std::hypot(dx, d.y[i] - g.y);
            worst = std::max(worst, (g.r - dist) / g.r);
        }
    }
    return worst;
}

// After every step, no point is inside a grain by more than 2% of its radius. Projection
// leaves a point on the surface of the grain it resolved; only a crevice where overlapping
// grains meet can push it back into a neighbour, by a small amount.
TEST(Collisions, NoPointDeepInsideAGrainAfterAnyStep) {
    const SimParams p;
    double worst = 0.0;
    for (std::uint64_t seed : {1, 2, 3}) {
        const Medium m = test::random_medium(0.6, seed);
        const GrainGrid grid = build_grain_grid(m);
        std::vector<std::uint8_t> touched(m.grains.size(), 0);
        for (double x0 : {0.2, 0.5, 0.8}) {
            Droplet d = make_droplet(p, x0, start_height(m, p));
            compute_forces(p, d);
            for (int s = 0; s < 6000; ++s) {
                verlet_step(p, &grid, Broadphase::grid, d, touched.data());
                worst = std::max(worst, max_relative_depth(m, d));
            }
        }
    }
    EXPECT_LT(worst, 0.02);
}

TEST(Collisions, StraightVerticalChannelGivesTortuosityOne) {
    // Two columns of touching grains leave a channel 0.12 wide around x = 0.5 (droplet: 0.09).
    std::vector<Grain> g;
    const double r = 0.05;
    for (double y = 0.0; y <= 1.0 + 1e-12; y += r) {
        g.push_back({0.5 - 0.06 - r, y, r});
        g.push_back({0.5 + 0.06 + r, y, r});
    }
    const Medium m = test::medium_of(g);
    const SimParams p;
    for (double x0 : {0.5, 0.49, 0.515}) {
        const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, x0);
        ASSERT_EQ(res.status, Status::exited) << res.reason;
        EXPECT_NEAR(res.tortuosity, 1.0, 0.01) << "x0 = " << x0;
    }
}

TEST(Collisions, DropletGoesAroundALoneGrain) {
    const Medium m = test::medium_of({{0.5, 0.5, 0.1}});
    const SimParams p;
    for (double x0 : {0.5, 0.51, 0.47}) {
        const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, x0);
        ASSERT_EQ(res.status, Status::exited) << "x0 = " << x0 << ": " << res.reason;
        EXPECT_GT(res.tortuosity, 1.0 + 1e-3) << "x0 = " << x0;
        EXPECT_EQ(res.touched_grains, std::vector<int>{0});
    }
}

TEST(Collisions, ClosedFloorIsStuckWellBeforeTheTimeCap) {
    std::vector<Grain> g;
    for (int i = 0; i < 20; ++i) g.push_back({0.05 * i, 0.5, 0.04});  // overlapping: closed
    const Medium m = test::medium_of(g);
    const SimParams p;
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.5);
    EXPECT_EQ(res.status, Status::stuck);
    EXPECT_LT(res.sim_time, 0.2 * p.max_time);
    EXPECT_FALSE(res.touched_grains.empty());
}

TEST(Collisions, PeriodicImagesCatchADropletAtTheSeam) {
    // A grain centred on x = 0 also blocks a droplet falling at x = W (its periodic image).
    const Medium m = test::medium_of({{0.0, 0.5, 0.1}});
    const SimParams p;
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.99);
    ASSERT_EQ(res.status, Status::exited);
    EXPECT_EQ(res.touched_grains, std::vector<int>{0});
    EXPECT_GT(res.tortuosity, 1.0 + 1e-3);
}

TEST(Collisions, SideWallsKeepTheDropletInside) {
    Medium m = test::random_medium(0.7, 5);
    m.domain.periodic_x = false;
    for (Grain& g : m.grains) g.x = std::clamp(g.x, g.r, 1.0 - g.r);
    const SimParams p;
    SimOptions opt;
    opt.record_path = true;
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.02, opt);
    ASSERT_NE(res.status, Status::failed);
    for (const PathPoint& q : res.path) {
        EXPECT_GE(q.x, 0.0);
        EXPECT_LE(q.x, 1.0);
    }
}

TEST(Collisions, GridAndBruteForceGiveTheSameBits) {
    const SimParams p;
    for (double radius : {0.05, 0.02}) {
        const Medium m = test::random_medium(0.65, 7, radius);
        const GrainGrid grid = build_grain_grid(m);
        SimOptions brute;
        brute.broadphase = Broadphase::brute_force;
        for (double x0 : {0.1, 0.37, 0.5, 0.81}) {
            const DropletResult a = simulate_droplet(m, grid, p, x0);
            const DropletResult b = simulate_droplet(m, grid, p, x0, brute);
            EXPECT_EQ(a.status, b.status);
            EXPECT_EQ(a.steps, b.steps);
            EXPECT_EQ(a.path_length, b.path_length) << "r = " << radius << ", x0 = " << x0;
            EXPECT_EQ(a.touched_grains, b.touched_grains);
        }
    }
}

TEST(Failures, ABlownUpDropletIsReportedFailedNotCrashed) {
    // A time step far beyond the springs' stability: the ring explodes within a few steps.
    SimParams p;
    p.ks = 1e9;
    p.dt = 1e-3;
    const Medium m = test::random_medium(0.7, 1);
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.5);
    EXPECT_EQ(res.status, Status::failed);
    EXPECT_FALSE(res.reason.empty());
    EXPECT_TRUE(std::isnan(res.tortuosity));
}

TEST(Failures, PressureClampIsCounted) {
    // A tiny gas constant lets gravity and contact crush the ring below the clamp area.
    SimParams p;
    p.nRT = 1e-6;
    p.area_clamp = 0.5;
    const Medium m = test::random_medium(0.6, 2);
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.5);
    EXPECT_GT(res.pressure_clamps, 0);
}

TEST(Failures, AClampOnEveryStepIsAFailedRunInBothKernels) {
    // No gas to speak of and a clamp at 99% of pi R0^2 (above the start ring's polygon area):
    // the pressure never sees the real area, so the droplet exits with a meaningless T.
    SimParams p;
    p.nRT = 1e-3;
    p.area_clamp = 0.99;
    const Medium m = test::random_medium(0.8, 2);
    const DropletResult res = simulate_droplet(m, build_grain_grid(m), p, 0.5);
    EXPECT_EQ(res.status, Status::failed);
    EXPECT_EQ(res.pressure_clamps, res.steps);
    EXPECT_TRUE(std::isnan(res.tortuosity));
    EXPECT_NE(res.reason.find("area clamp acted on every one"), std::string::npos) << res.reason;
    // The batch kernel (8 starts) reaches the same verdict for every start.
    const std::vector<double> x0s = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
    const std::vector<DropletResult> batch = simulate_droplets(m, p, x0s);
    for (std::size_t k = 0; k < x0s.size(); ++k) {
        const DropletResult one = simulate_droplet(m, build_grain_grid(m), p, x0s[k]);
        EXPECT_EQ(batch[k].status, one.status) << k;
        EXPECT_EQ(batch[k].reason, one.reason) << k;
        EXPECT_EQ(batch[k].pressure_clamps, one.pressure_clamps) << k;
    }
}

}  // namespace
}  // namespace droptort
