#include "search/beam_search.hpp"

#include <algorithm>
#include <cmath>

#include "core/random_stream.hpp"

namespace droptort {

const SettingsTable<BeamSettings>& beam_table() {
    using S = BeamSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("beam", &S::beam, 1, 1024, "B partial layouts kept per round");
        t.integer("children", &S::children, 1, 1024, "C placements tried per partial layout and round");
        t.real("window", &S::window, open_closed(0.0, 10.0),
               "the next grain goes under path points up to this far below the lowest placed grain ...");
        t.real("above", &S::above, closed(0.0, 10.0), "... and up to this far above it");
        t.integer("constructions", &S::constructions, 0, 1000, "top-down builds before the polish");
        t.real("overlap", &S::overlap, closed(0.0, 2.0),
               "a placed grain's centre keeps overlap x (r_i + r_j) from every grain placed before");
        t.integer("tries", &S::tries, 1, 1000, "placements drawn per child until one keeps that distance");
        // The polish is the path-guided search with these settings (its batch, its moves; the
        // placements read ahead, droplet_radius and path_every too).
        t.include(path_guided_table(), &S::polish);
        return t;
    }();
    return table;
}

OptimizerSpec beam_spec() {
    return table_spec<BeamSearch>(
        "beam", "structure",
        "constructive beam search: grows the layout top-down, grain by grain under the droplets' paths, then polishes it path-guided",
        "Grows a layout top-down instead of perturbing it as a whole. A droplet's path up to time t depends only on "
        "the grains it met before t, so a structure can be built grain by grain at the front of the path: every grain "
        "starts parked on the bottom edge, and each round places the next one, in each of C ways, just under the "
        "droplets' recorded paths a little below the lowest grain placed so far; the B partial layouts of highest "
        "value survive the round. After `constructions` builds the path-guided search polishes the best feasible "
        "layout for the rest of the budget.",
        "", beam_table());
}

BeamSearch::BeamSearch(BeamSettings s)
    : s_(s), polish_(make_optimizer("path-guided", path_guided_table().to_json(s_.polish))) {}

namespace {

// Streams of the construction phase, far from the polish's (which start at 1).
constexpr std::uint64_t kBeamStreams = 1ull << 62;

struct Partial {
    std::vector<double> x;
    std::size_t placed = 0;  // grains placed, in index order
    double depth = 0.0;      // y of the lowest placed grain (H before the first)
    std::vector<std::vector<PathPoint>> paths;
};

// The runs of consecutive path points with y in [lo, hi], each run as its own path (the
// motion at a point is read from its successor).
std::vector<std::vector<PathPoint>> points_between(const std::vector<std::vector<PathPoint>>& paths, double lo,
                                                   double hi) {
    std::vector<std::vector<PathPoint>> out;
    for (const auto& p : paths) {
        std::vector<PathPoint> run;
        for (const PathPoint& q : p) {
            if (q.y >= lo && q.y <= hi) {
                run.push_back(q);
            } else if (!run.empty()) {
                run.push_back(q);  // the next point gives the last one's motion
                out.push_back(std::move(run));
                run.clear();
            }
        }
        if (!run.empty()) out.push_back(std::move(run));
    }
    return out;
}

// Whether grain 'placed' of x keeps overlap x (r_i + r_j), and at least a surface gap of
// min_gap, from grains 0 .. placed - 1 (x wraps over 'width' when periodic).
bool keeps_distance(const std::vector<double>& x, const std::vector<GrainCoords>& grains, std::size_t placed,
                    double width, bool periodic, double overlap, double min_gap) {
    const GrainCoords& g = grains[placed];
    for (std::size_t i = 0; i < placed; ++i) {
        double dx = std::abs(x[g.cx] - x[grains[i].cx]);
        if (periodic) {
            dx = std::fmod(dx, width);
            dx = std::min(dx, width - dx);
        }
        const double touching = g.r + grains[i].r;
        const double dy = x[g.cy] - x[grains[i].cy],
                     d = min_gap > 0.0 ? std::max(overlap * touching, touching + min_gap) : overlap * touching;
        if (dx * dx + dy * dy < d * d) return false;
    }
    return true;
}

}  // namespace

void BeamSearch::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    const Objective& objective = ev.objective();
    const auto first = ev.evaluate_start();
    if (!first) return;
    double height = 0.0;
    const std::vector<GrainCoords> grains = grain_coords(space, height);
    const double phi0 = first->porosity;
    const double width = grains.empty() ? 0.0 : space.upper[grains.front().cx];
    const bool periodic = !grains.empty() && space.periodic[grains.front().cx];
    if (!grains.empty()) {
        // Construction keeps children by value, stuck ones too, so they are simulated in full;
        // but a failed child and one whose porosity is below the band are dropped whatever
        // else they did, and the kept ones' paths are what the evaluation records.
        EvaluationShortcuts sc;
        sc.stop_at_failure = true;
        sc.skip_below_band = true;
        sc.path_every = s_.polish.path_every;
        const Evaluator::Shortcuts declared(ev, sc);
        for (int build = 0; build < s_.constructions && !ev.stopped(); ++build) {
            Partial empty;
            empty.x = space.start;
            for (const GrainCoords& g : grains) {
                empty.x[g.cx] = space.lower[g.cx];  // parked: stacked on the bottom edge at x = 0
                empty.x[g.cy] = 0.0;
            }
            empty.depth = height;
            if (!ev.evaluate(empty.x)) break;  // the empty layout in the trace: T of a free fall
            empty.paths = ev.probe_paths(empty.x, s_.polish.path_every);
            std::vector<Partial> beam{std::move(empty)};
            for (std::uint64_t round = 0; !ev.stopped(); ++round) {
                std::vector<std::vector<double>> batch;
                std::vector<std::size_t> parent;
                std::vector<double> depth;
                for (std::size_t b = 0; b < beam.size(); ++b) {
                    const Partial& p = beam[b];
                    if (p.placed >= grains.size()) continue;
                    const GrainCoords& g = grains[p.placed];
                    auto front = points_between(p.paths, p.depth - s_.window, p.depth + s_.above);
                    if (front.empty()) front = points_between(p.paths, 0.0, height);
                    for (int k = 0; k < s_.children; ++k) {
                        RandomStream rng(seed, kBeamStreams + ((static_cast<std::uint64_t>(build) * 1000003 + round) *
                                                                   static_cast<std::uint64_t>(s_.beam) + b) *
                                                                      static_cast<std::uint64_t>(s_.children) + k);
                        std::vector<double> x = p.x;
                        bool placed = false;
                        for (int t = 0; t < s_.tries && !placed; ++t) {
                            const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform(), u4 = rng.uniform();
                            if (!relocate_under_path(x, g.cx, g.cy, g.r, front, height, s_.polish, u1, u2, u3, u4))
                                break;
                            placed = keeps_distance(x, grains, p.placed, width, periodic, s_.overlap, objective.min_gap());
                        }
                        if (!placed) continue;
                        batch.push_back(std::move(x));
                        parent.push_back(b);
                        depth.push_back(std::min(p.depth, batch.back()[g.cy]));
                    }
                }
                if (batch.empty()) break;
                const auto results = ev.evaluate(batch);
                // Children that keep the porosity out of the region below the band (the constraint
                // violated from below), best value first (ties: the earlier child), B of them.
                std::vector<std::size_t> keep;
                for (std::size_t i = 0; i < batch.size(); ++i)
                    if (results[i] && results[i]->failed == 0 &&
                        !(results[i]->violation > 0.0 && results[i]->porosity < phi0))
                        keep.push_back(i);
                if (keep.empty()) break;
                std::stable_sort(keep.begin(), keep.end(),
                                 [&](std::size_t a, std::size_t b) { return results[a]->value > results[b]->value; });
                if (keep.size() > static_cast<std::size_t>(s_.beam)) keep.resize(static_cast<std::size_t>(s_.beam));
                std::vector<Partial> next;
                for (std::size_t i : keep) {
                    Partial c;
                    c.x = batch[i];
                    c.placed = beam[parent[i]].placed + 1;
                    c.depth = depth[i];
                    if (!ev.stopped()) c.paths = ev.probe_paths(c.x, s_.polish.path_every);
                    next.push_back(std::move(c));
                }
                beam = std::move(next);
            }
        }
    }
    // The polish, from the best feasible layout (the start if construction found none).
    if (ev.stopped()) return;
    if (const auto& best = ev.best()) polish_->run_from(ev, seed, best->layout, best->e);
    else polish_->run_from(ev, seed, space.start, *first);
}

}  // namespace droptort
