// Free fall without grains: the checks that need no medium (docs/model.md#determinism).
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

TEST(FreeFall, TortuosityIsOneWithoutGrains) {
    const Medium empty = test::medium_of({});
    const SimParams p;
    const GrainGrid grid = build_grain_grid(empty);
    for (double x0 : {0.5, 0.1234567, 0.9}) {
        const DropletResult r = simulate_droplet(empty, grid, p, x0);
        ASSERT_EQ(r.status, Status::exited);
        EXPECT_NEAR(r.tortuosity, 1.0, 1e-12) << "x0 = " << x0;
        EXPECT_TRUE(r.touched_grains.empty());
        EXPECT_EQ(r.pressure_clamps, 0);
    }
}

TEST(FreeFall, EquilibriumAreaMatchesThePaper) {
    // Pressure inflates the ring to the stretch limit: a regular 20-gon of radius 1.5 R0,
    // area 0.00626 (paper: 0.0063).
    const double s0 = equilibrium_area(SimParams{});
    EXPECT_NEAR(s0, 0.00626, 0.01 * 0.00626);
}

// Longest spring relative to its rest length.
double max_stretch_ratio(const Droplet& d) {
    double worst = 0.0;
    for (int i = 0; i < d.n(); ++i) {
        const int j = (i + 1) % d.n();
        worst = std::max(worst, std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) / d.d0[i]);
    }
    return worst;
}

TEST(FreeFall, CentreOfMassAcceleratesAtGWhileTheRingIsRound) {
    const SimParams p;
    Droplet d = make_droplet(p, 0.5, 1.2);
    compute_forces(p, d);
    auto com = [&](double& cx, double& cy) {
        cx = cy = 0.0;
        for (int i = 0; i < d.n(); ++i) {
            cx += d.x[i];
            cy += d.y[i];
        }
        cx /= d.n();
        cy /= d.n();
    };
    double cx, cy;
    com(cx, cy);
    std::vector<double> ys = {cy};
    int round_steps = 0;
    // Pressure inflates the ring; it stays a regular polygon until the springs reach the
    // stretch limit, where the Gauss-Seidel constraint passes break the symmetry slightly.
    for (;;) {
        verlet_step(p, nullptr, Broadphase::grid, d, nullptr);
        com(cx, cy);
        ys.push_back(cy);
        if (max_stretch_ratio(d) >= (1.0 + p.max_stretch) * (1.0 - 1e-9)) break;  // constraint acted
        const double r0 = std::hypot(d.x[0] - cx, d.y[0] - cy);
        for (int i = 1; i < d.n(); ++i)
            ASSERT_NEAR(std::hypot(d.x[i] - cx, d.y[i] - cy), r0, 1e-9 * r0) << "step " << ys.size();
        ASSERT_LT(++round_steps, 1000);
    }
    ASSERT_GE(round_steps, 10);
    for (std::size_t k = 1; k + 1 < ys.size(); ++k) {
        const double a = (ys[k + 1] - 2.0 * ys[k] + ys[k - 1]) / (p.dt * p.dt);
        EXPECT_NEAR(a, p.gravity_y, 1e-6 * std::abs(p.gravity_y)) << "step " << k;
    }
}

// Worst spring stretch over 500 free-fall steps with the given number of passes.
double worst_stretch(int passes) {
    SimParams p;
    p.constraint_passes = passes;
    Droplet d = make_droplet(p, 0.0, 0.0);
    compute_forces(p, d);
    double worst = 0.0;
    for (int s = 0; s < 500; ++s) {
        verlet_step(p, nullptr, Broadphase::grid, d, nullptr);
        worst = std::max(worst, max_stretch_ratio(d));
    }
    return worst;
}

TEST(FreeFall, ConstraintPassesHoldTheStretchLimit) {
    // Five Gauss-Seidel passes keep every spring within 5% of 1.5 d0; without the
    // constraint the pressure stretches the springs far past it.
    EXPECT_LT(worst_stretch(5), 1.5 * 1.05);
    EXPECT_GT(worst_stretch(5), 1.5 * 0.999);
    EXPECT_GT(worst_stretch(0), 1.5 * 1.2);
}

TEST(FreeFall, ShoelaceAreaOfTheInitialRing) {
    const SimParams p;
    const Droplet d = make_droplet(p, 0.3, 0.7);
    const double polygon = 0.5 * p.np * p.R0 * p.R0 * std::sin(2.0 * M_PI / p.np);
    EXPECT_NEAR(ring_area(d), polygon, 1e-15);
}

}  // namespace
}  // namespace droptort
