#include "search/path_guided.hpp"

#include <algorithm>
#include <cmath>

#include "core/random_stream.hpp"
#include "search/acceptance.hpp"

namespace droptort {

const SettingsTable<PathGuidedSettings>& path_guided_moves_table() {
    using S = PathGuidedSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.real("relocate", &S::relocate, closed(0.0, 1.0),
               "probability that a candidate relocates untouched grains to just under the droplets' recorded paths");
        t.integer("moves", &S::moves, 1, 1000, "grains a relocation moves: 1 ... moves, uniform");
        t.real("touched", &S::touched, closed(0.0, 1.0),
               "probability that a candidate moves one touched grain by +-touched_step instead (at most 1 - relocate; "
               "otherwise every coordinate jitters by +-step)");
        t.real("step", &S::step, open_closed(0.0, 1.0), "jitter of every coordinate, a fraction of its box width");
        t.real("touched_step", &S::touched_step, open_closed(0.0, 1.0), "move of a touched grain's x and y (box units)");
        t.real("droplet_radius", &S::droplet_radius, closed(0.0, 1.0),
               "distance from the path to a relocated grain's surface");
        t.real("ahead", &S::ahead, closed(0.0, 10.0),
               "how far ahead of the motion a relocated grain goes, uniform in [0, ahead] times droplet_radius plus "
               "the grain's radius");
        t.integer("path_every", &S::path_every, 1, 100000, "the recorded paths have a point every this many steps");
        t.check([](const S& s, const SettingsTable<S>::Path& at) {
            if (s.touched > 1.0 - s.relocate)
                throw InputError(at("touched"), "must be in [0, 1 - relocate] (got " + number_text(s.touched) + ")");
        });
        return t;
    }();
    return table;
}

const SettingsTable<PathGuidedSettings>& path_guided_table() {
    using S = PathGuidedSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("batch", &S::batch, 1, 4096, "K candidates per iteration, evaluated in parallel; the best improving one is accepted");
        t.include(path_guided_moves_table());
        return t;
    }();
    return table;
}

OptimizerSpec path_guided_spec() {
    return table_spec<PathGuidedSearch>(
        "path-guided", "structure",
        "local search whose moves put untouched grains under the droplets' recorded paths (batch K in parallel)",
        "The paper's accept-if-better loop with moves that use what the simulation tells. Most grains of a layout "
        "are never touched by a droplet, so most coordinates have no effect on T. A relocation move puts such grains "
        "just under the droplets' recorded centre-of-mass paths, ahead of the motion, so that a falling droplet is "
        "caught and deflected sideways and a rolling one finds a floor that carries it on. Mixed with the paper's moves "
        "(one touched grain moved, or every grain jittered); K candidates per iteration, evaluated in parallel, the best "
        "improving one accepted; the paths are probed again after each acceptance. Also the polish of the ramp search "
        "and the beam search.",
        "", path_guided_table());
}

bool relocate_under_path(std::vector<double>& x, std::size_t cx, std::size_t cy, double radius,
                         const std::vector<std::vector<PathPoint>>& paths, double height,
                         const PathGuidedSettings& s, double u1, double u2, double u3, double u4) {
    // Points inside the medium, as (path, index) pairs, in path order.
    std::size_t inside = 0;
    for (const auto& p : paths)
        for (const PathPoint& q : p) inside += q.y >= 0.0 && q.y <= height;
    if (inside == 0) return false;
    std::size_t pick = std::min(inside - 1, static_cast<std::size_t>(u1 * static_cast<double>(inside)));
    for (const auto& p : paths) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!(p[i].y >= 0.0 && p[i].y <= height)) continue;
            if (pick-- > 0) continue;
            // The motion at this point; a droplet at rest counts as falling.
            // (A run of one point, as the beam search's window can cut, has no motion: falling.)
            const PathPoint& a = i + 1 < p.size() ? p[i] : p[i > 0 ? i - 1 : i];
            const PathPoint& b = i + 1 < p.size() ? p[i + 1] : p[i];
            double vx = b.x - a.x, vy = b.y - a.y;
            const double len = std::hypot(vx, vy);
            if (len < 1e-12) {
                vx = 0.0;
                vy = -1.0;
            } else {
                vx /= len;
                vy /= len;
            }
            // The normal on the lower side of the motion; for a (nearly) vertical fall either
            // side, so the grain deflects the droplet left or right.
            double nx = vy, ny = -vx;
            if (ny > 0.0) {
                nx = -nx;
                ny = -ny;
            }
            if (std::abs(vx) < 0.3 && u2 < 0.5) nx = -nx;
            const double reach = s.droplet_radius + radius;
            const double ahead = s.ahead * reach * u3;
            const double depth = reach * (0.5 + 0.5 * u4);  // < reach: the grain is in the way
            x[cx] = p[i].x + vx * ahead + nx * depth;
            x[cy] = p[i].y + vy * ahead + ny * depth;
            return true;
        }
    }
    return false;
}

std::vector<GrainCoords> grain_coords(const SearchSpace& space, double& height) {
    // A grain's y follows its x (search_space_of, and a subspace keeps the order).
    std::vector<GrainCoords> grains;
    height = 0.0;
    for (std::size_t c = 0; c + 1 < space.axis.size(); ++c) {
        if (space.axis[c] != 0 || space.axis[c + 1] != 1 || space.grain[c + 1] != space.grain[c]) continue;
        grains.push_back({space.grain[c], c, c + 1, space.radius[c]});
        height = std::max(height, space.upper[c + 1]);
    }
    return grains;
}

void path_guided_variation(std::vector<double>& x, const SearchSpace& space, const std::vector<GrainCoords>& grains,
                           double height, const std::vector<std::vector<PathPoint>>& paths,
                           const std::vector<int>& touched_grains, const PathGuidedSettings& s, RandomStream& rng) {
    std::vector<std::size_t> touched, untouched;  // indices into 'grains'
    for (std::size_t g = 0; g < grains.size(); ++g)
        (std::binary_search(touched_grains.begin(), touched_grains.end(), grains[g].grain) ? touched : untouched)
            .push_back(g);
    const double kind = rng.uniform();
    if (kind < s.relocate && !paths.empty() && !grains.empty()) {
        const std::vector<std::size_t>& pool = untouched.empty() ? touched : untouched;
        const int n = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(s.moves)));
        for (int j = 0; j < n; ++j) {
            const GrainCoords& g = grains[pool[rng.below(pool.size())]];
            const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform(), u4 = rng.uniform();
            relocate_under_path(x, g.cx, g.cy, g.r, paths, height, s, u1, u2, u3, u4);
        }
    } else if (kind < s.relocate + s.touched && !touched.empty()) {
        const GrainCoords& g = grains[touched[rng.below(touched.size())]];
        x[g.cx] += rng.uniform(-s.touched_step, s.touched_step);
        x[g.cy] += rng.uniform(-s.touched_step, s.touched_step);
    } else {
        for (std::size_t c = 0; c < x.size(); ++c) {
            const double w = space.upper[c] - space.lower[c];
            x[c] += rng.uniform(-s.step, s.step) * w;
        }
    }
}

void path_guided_descent(Evaluator& ev, std::uint64_t seed, std::uint64_t stream0, std::vector<double> current,
                         Evaluation cur, const PathGuidedSettings& s) {
    const SearchSpace& space = ev.space();
    double height = 0.0;
    const std::vector<GrainCoords> grains = grain_coords(space, height);
    // The descent reads nothing of an infeasible candidate but that it is one (best_improvement),
    // and the paths only of the one it accepts: the evaluation records them (path_every).
    const Evaluator::Shortcuts declared(ev, Evaluator::fitness_only(grains.empty() ? 0 : s.path_every));
    auto paths = grains.empty() ? std::vector<std::vector<PathPoint>>{} : ev.probe_paths(current, s.path_every);
    // A candidate moves a few grains of the current layout: its droplets resume from the
    // current one's where those grains leave them unchanged (Evaluator::moves_of).
    Evaluator::Moves moves(ev);
    moves.of(current);
    for (long it = 1; !ev.stopped(); ++it) {
        std::vector<std::vector<double>> batch(static_cast<std::size_t>(s.batch), current);
        for (int k = 0; k < s.batch; ++k) {
            // Stream per (iteration, candidate): the same candidates whatever the threads.
            RandomStream rng(seed, stream0 + static_cast<std::uint64_t>(it) * static_cast<std::uint64_t>(s.batch) + k);
            path_guided_variation(batch[static_cast<std::size_t>(k)], space, grains, height, paths, cur.touched_grains,
                                  s, rng);
        }
        const auto results = ev.evaluate(batch);
        const int pick = best_improvement(results, cur);
        if (pick >= 0) {
            current = batch[static_cast<std::size_t>(pick)];
            cur = *results[static_cast<std::size_t>(pick)];
            moves.of(current);
            if (!grains.empty() && !ev.stopped()) paths = ev.probe_paths(current, s.path_every);
        }
    }
}

void PathGuidedSearch::run(Evaluator& ev, std::uint64_t seed) {
    const auto first = ev.evaluate_start();
    if (!first) return;
    path_guided_descent(ev, seed, 1, ev.space().start, *first, s_);
}

void PathGuidedSearch::run_from(Evaluator& ev, std::uint64_t seed, const std::vector<double>& layout,
                                const Evaluation& e) {
    if (!ev.stopped()) path_guided_descent(ev, seed, 1, layout, e, s_);
}

}  // namespace droptort
