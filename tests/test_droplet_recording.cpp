// Resuming recorded droplets (core/droplet_recording.hpp): a droplet of a medium that differs
// from a recorded one in a few grains, resumed from the recording, ends with simulate_droplet's
// result bit for bit, on any thread count, with and without a stop rule and a compact path;
// and the rule's box-to-cells question, periodic wrap included.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/droplet_recording.hpp"
#include "core/simulation.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const DropletResult& a, const DropletResult& b) {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_TRUE(same_bits(a.tortuosity, b.tortuosity)) << a.tortuosity << " vs " << b.tortuosity;
    EXPECT_TRUE(same_bits(a.path_length, b.path_length));
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_TRUE(same_bits(a.sim_time, b.sim_time));
    EXPECT_EQ(a.touched_grains, b.touched_grains);
    EXPECT_EQ(a.pressure_clamps, b.pressure_clamps);
    EXPECT_TRUE(same_bits(a.area_min, b.area_min));
    EXPECT_TRUE(same_bits(a.area_max, b.area_max));
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i) {
        EXPECT_TRUE(same_bits(a.path[i].t, b.path[i].t));
        EXPECT_TRUE(same_bits(a.path[i].x, b.path[i].x));
        EXPECT_TRUE(same_bits(a.path[i].y, b.path[i].y));
    }
}

std::vector<double> starts(int n) {
    std::vector<double> x;
    for (int k = 0; k < n; ++k) x.push_back(0.05 + 0.9 * (k + 0.37) / n);
    return x;
}

// The grain nearest (x, y) moved by (dx, dy).
Medium moved(Medium m, double x, double y, double dx, double dy) {
    std::size_t best = 0;
    double d2 = 1e300;
    for (std::size_t i = 0; i < m.grains.size(); ++i) {
        const double ex = m.grains[i].x - x, ey = m.grains[i].y - y;
        if (ex * ex + ey * ey < d2) {
            d2 = ex * ex + ey * ey;
            best = i;
        }
    }
    m.grains[best].x += dx;
    m.grains[best].y += dy;
    return m;
}

struct Recorded {
    DropletGroupResult result;
    MediumRecording recording;
};

Recorded run(const Medium& m, const std::vector<double>& x0s, const MediumRecording* from, const SimOptions& opt = {},
        DropletGroupStop stop = {}) {
    Recorded r;
    DropletGroup g{&m, x0s, stop};
    g.resume = from;
    g.record = &r.recording;
    g.record_every = 64;
    r.result = std::move(simulate_droplet_groups(std::span<const DropletGroup>(&g, 1), SimParams{}, opt).front());
    return r;
}

long total(const std::vector<long>& v) {
    long s = 0;
    for (long x : v) s += x;
    return s;
}

void check_resumed(const Medium& parent, const Medium& child, const SimOptions& opt, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const std::vector<double> x0s = starts(24);
    const Recorded first = run(parent, x0s, nullptr, opt);
    EXPECT_EQ(total(first.result.resumed), 0);
    const Recorded second = run(child, x0s, &first.recording, opt);
    const std::vector<DropletResult> fresh = simulate_droplets(child, SimParams{}, x0s, opt);
    long steps = 0;
    for (std::size_t k = 0; k < x0s.size(); ++k) {
        SCOPED_TRACE("start " + std::to_string(k));
        ASSERT_EQ(second.result.ended[k], 1);
        expect_same(second.result.drops[k], fresh[k]);
        EXPECT_LE(second.result.resumed[k], fresh[k].steps);
        steps += fresh[k].steps;
    }
    // Some droplets resumed part of the way in: the rule found intervals before the change.
    EXPECT_GT(total(second.result.resumed), steps / 20);
    EXPECT_LT(total(second.result.resumed), steps);
    // The child's recording serves a grandchild just as well (it began as a copy of the parent's).
    const Medium grandchild = moved(child, 0.3, 0.2, -0.01, 0.0);
    const Recorded third = run(grandchild, x0s, &second.recording, opt);
    const std::vector<DropletResult> fresh3 = simulate_droplets(grandchild, SimParams{}, x0s, opt);
    for (std::size_t k = 0; k < x0s.size(); ++k) expect_same(third.result.drops[k], fresh3[k]);
}

// The grain the most droplets touched, moved by (dx, dy): a change the droplets meet.
Medium moved_most_touched(Medium m, const std::vector<double>& x0s, double dx, double dy) {
    std::vector<int> hits(m.grains.size(), 0);
    for (const DropletResult& d : simulate_droplets(m, SimParams{}, x0s))
        for (int g : d.touched_grains) ++hits[static_cast<std::size_t>(g)];
    const std::size_t g = static_cast<std::size_t>(std::max_element(hits.begin(), hits.end()) - hits.begin());
    m.grains[g].x += dx;
    m.grains[g].y += dy;
    return m;
}

TEST(DropletRecording, AResumedDropletEndsWithTheFreshResultBitForBit) {
    const Medium m = default_medium();
    // A grain low in the box: most droplets resume well in; on 1 and 2 threads.
    check_resumed(m, moved(m, 0.5, 0.25, 0.004, -0.003), {}, 1);
    check_resumed(m, moved(m, 0.2, 0.15, -0.006, 0.002), {}, 2);
    // The grain most droplets hit, moved a little: each of them changes at its first contact.
    check_resumed(m, moved_most_touched(m, starts(24), 0.002, 0.001), {}, 2);
}

TEST(DropletRecording, ResumesWithACompactPathAndBetweenWalls) {
    SimOptions o;
    o.path_every = 20;
    const Medium m = default_medium();
    check_resumed(m, moved(m, 0.7, 0.3, 0.005, 0.0), o, 2);
    Medium w = test::random_medium(0.75, 5);
    w.domain.periodic_x = false;
    for (Grain& g : w.grains) g.x = std::clamp(g.x, g.r, 1.0 - g.r);
    check_resumed(w, moved(w, 0.5, 0.2, 0.005, 0.005), {}, 2);
}

TEST(DropletRecording, AnUnchangedMediumTakesEveryRecordedResult) {
    const Medium m = default_medium();
    const std::vector<double> x0s = starts(12);
    const Recorded first = run(m, x0s, nullptr);
    const Recorded again = run(m, x0s, &first.recording);
    for (std::size_t k = 0; k < x0s.size(); ++k) {
        expect_same(again.result.drops[k], first.result.drops[k]);
        EXPECT_EQ(again.result.resumed[k], first.result.drops[k].steps);
    }
}

TEST(DropletRecording, AnIncompatibleRecordingIsNotUsed) {
    const Medium m = default_medium();
    const std::vector<double> x0s = starts(8);
    const Recorded first = run(m, x0s, nullptr);
    Medium bigger = m;
    bigger.grains[0].r *= 1.5;  // another maximum radius: another grid
    const Recorded second = run(bigger, x0s, &first.recording);
    EXPECT_EQ(total(second.result.resumed), 0);
    const std::vector<double> other = {0.111, 0.222, 0.333, 0.444, 0.555};  // starts not recorded
    const Recorded third = run(m, other, &first.recording);
    EXPECT_EQ(total(third.result.resumed), 0);
}

TEST(DropletRecording, AStopRuleDecidesTheSameWithResumedDroplets) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    Medium m = test::random_medium(0.6, 3);  // dense: many droplets stuck
    const std::vector<double> x0s = starts(24);
    DropletGroupStop stop;
    stop.stuck = 3;
    const Recorded first = run(m, x0s, nullptr, {}, stop);
    const Medium child = moved(m, 0.5, 0.2, 0.004, 0.0);
    const Recorded plain = [&] {
        Recorded r;
        DropletGroup g{&child, x0s, stop};
        r.result = simulate_droplet_groups(std::span<const DropletGroup>(&g, 1), SimParams{}).front();
        return r;
    }();
    const Recorded resumed = run(child, x0s, &first.recording, {}, stop);
    ASSERT_GE(plain.result.decided_at, 0) << "the rule decides this group";
    EXPECT_GT(total(resumed.result.resumed), 0);
    EXPECT_EQ(plain.result.decided_at, resumed.result.decided_at);
    EXPECT_EQ(plain.result.ended, resumed.result.ended);
    for (std::size_t k = 0; k < x0s.size(); ++k)
        if (plain.result.ended[k]) expect_same(plain.result.drops[k], resumed.result.drops[k]);
}

TEST(DropletRecording, ABoxMeetsTheChangedCellsItsPositionsCanUse) {
    // Two grains; the second moved: the cells around its old and new places are changed.
    Medium a;
    a.domain.width = 1.0;
    a.domain.height = 1.0;
    a.domain.periodic_x = true;
    a.grains = {{0.5, 0.5, 0.05}, {0.02, 0.3, 0.05}};
    Medium b = a;
    b.grains[1].x = 0.03;
    const GrainGrid ga = build_grain_grid(a), gb = build_grain_grid(b);
    const ChangedCells changed(ga, gb);
    ASSERT_TRUE(changed.any());
    const auto touches = [&](double x0, double x1, double y0, double y1) {
        const double box[4] = {x0, x1, y0, y1};
        return changed.touches(box);
    };
    EXPECT_FALSE(touches(0.4, 0.6, 0.45, 0.55));   // around the unchanged grain
    EXPECT_TRUE(touches(0.0, 0.05, 0.28, 0.32));   // on the moved one
    EXPECT_TRUE(touches(0.97, 1.01, 0.28, 0.32));  // across the periodic edge onto it
    EXPECT_TRUE(touches(-0.02, 0.01, 0.28, 0.32)); // from the left image
    EXPECT_TRUE(touches(1.97, 2.01, 0.28, 0.32));  // one period on
    EXPECT_FALSE(touches(0.4, 0.6, 0.28, 0.32));   // the same height, far from it
    EXPECT_TRUE(touches(0.4, 1.5, 0.28, 0.32));    // wider than the box: every column
    EXPECT_FALSE(touches(0.0, 0.05, 0.8, 0.9));    // above it
    const double empty[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    EXPECT_FALSE(changed.touches(empty));
    // Between walls the edge does not wrap.
    a.domain.periodic_x = b.domain.periodic_x = false;
    a.grains[1].x = 0.06;
    b.grains[1].x = 0.07;
    const GrainGrid wa = build_grain_grid(a), wb = build_grain_grid(b);
    const ChangedCells walls(wa, wb);
    const double far_right[4] = {0.9, 0.99, 0.28, 0.32};
    const double at_it[4] = {0.0, 0.1, 0.28, 0.32};
    EXPECT_FALSE(walls.touches(far_right));
    EXPECT_TRUE(walls.touches(at_it));
}

}  // namespace
}  // namespace droptort
