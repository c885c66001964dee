#include "search/ramp_search.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/medium.hpp"
#include "core/random_stream.hpp"
#include "objectives/chain_encoding.hpp"
#include "search/acceptance.hpp"

namespace droptort {

nlohmann::json RampSearch::settings() const {
    nlohmann::json j = path_guided_moves_to_json(s_.polish);
    j.update({{"max_ramps", s_.max_ramps},
              {"samples", s_.samples},
              {"elites", s_.elites},
              {"refine", s_.refine},
              {"ramp_step", s_.step},
              {"patience", s_.patience},
              {"batch", s_.polish.batch}});
    return j;
}

namespace {

// Streams of phases 1 and 2, far from the polish's (which start at 1).
constexpr std::uint64_t kSampleStreams = 3ull << 61;
constexpr std::uint64_t kRefineStreams = 5ull << 60;

// The encoding's parameters of R ramps with their box (objectives/chain_encoding.hpp).
struct RampBox {
    std::vector<double> lo, hi;
};
RampBox ramp_box(int ramps, double width, double height) {
    RampBox b;
    for (int c = 0; c < ramps; ++c) {
        b.lo.insert(b.lo.end(), {0.0, 0.0, -std::numbers::pi, 0.5, 0.0});
        b.hi.insert(b.hi.end(), {width, height, 0.0, 1.5, 1.0});
    }
    return b;
}

// A candidate of phase 1 or 2: its ramp count, parameters and decoded layout.
struct Ramps {
    int count = 0;
    std::vector<double> p;
    std::vector<double> layout;
    Evaluation e;
};

}  // namespace

void RampSearch::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    const auto first = ev.evaluate_start();
    if (!first) return;
    double height = 0.0;
    const std::vector<GrainCoords> grains = grain_coords(space, height);
    // The encoding lays every grain of the medium: only a full layout space has them all.
    const bool full = !grains.empty() && grains.size() * 2 == space.size();
    std::optional<Ramps> best;
    if (full) {
        Medium base;
        base.domain.width = space.upper[grains.front().cx];
        base.domain.height = height;
        base.domain.periodic_x = space.periodic[grains.front().cx];
        for (const GrainCoords& g : grains) base.grains.push_back({space.start[g.cx], space.start[g.cy], g.r});
        const double porosity_floor = ramp_porosity_floor(ev.objective(), base);
        const auto decode = [&](Ramps& c) {
            const std::vector<double> xy = decode_ramps(base, c.count, c.p, porosity_floor);
            c.layout = space.start;
            for (std::size_t g = 0; g < grains.size(); ++g) {
                c.layout[grains[g].cx] = xy[2 * g];
                c.layout[grains[g].cy] = xy[2 * g + 1];
            }
        };
        const auto better = [](const Ramps& a, const Ramps& b) {  // feasible first, then fitness
            if (a.e.feasible != b.e.feasible) return a.e.feasible;
            return a.e.fitness > b.e.fitness;
        };
        const std::size_t K = static_cast<std::size_t>(s_.polish.batch);
        // Phase 1: random ramp layouts, K per batch; the `elites` best kept (ties: the earlier).
        std::vector<Ramps> elites;
        for (long i = 0; i < s_.samples && !ev.stopped();) {
            std::vector<Ramps> batch;
            for (; batch.size() < K && i < s_.samples; ++i) {
                RandomStream rng(seed, kSampleStreams + static_cast<std::uint64_t>(i));
                Ramps c;
                c.count = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(s_.max_ramps)));
                const RampBox box = ramp_box(c.count, base.domain.width, height);
                for (std::size_t k = 0; k < box.lo.size(); ++k) c.p.push_back(rng.uniform(box.lo[k], box.hi[k]));
                double total = 0.0;  // every grain taken: the weights scaled to sum 1
                for (int r = 0; r < c.count; ++r) total += c.p[static_cast<std::size_t>(r * kRampParameters + 4)];
                for (int r = 0; r < c.count; ++r) {
                    double& w = c.p[static_cast<std::size_t>(r * kRampParameters + 4)];
                    w = total > 0.0 ? w / total : 1.0 / c.count;
                }
                decode(c);
                batch.push_back(std::move(c));
            }
            std::vector<std::vector<double>> xs;
            for (const Ramps& c : batch) xs.push_back(c.layout);
            const auto results = ev.evaluate(xs);
            for (std::size_t k = 0; k < batch.size(); ++k) {
                if (!results[k]) continue;
                batch[k].e = *results[k];
                elites.push_back(std::move(batch[k]));
            }
            std::stable_sort(elites.begin(), elites.end(), better);
            if (elites.size() > static_cast<std::size_t>(s_.elites)) elites.resize(static_cast<std::size_t>(s_.elites));
        }
        // Phase 2: accept-if-better over each elite's ramp parameters.
        for (std::size_t el = 0; el < elites.size() && !ev.stopped(); ++el) {
            Ramps cur = elites[el];
            const RampBox box = ramp_box(cur.count, base.domain.width, height);
            double step = s_.step;
            int idle = 0;
            for (long used = 0, it = 0; used < s_.refine && !ev.stopped(); ++it) {
                std::vector<Ramps> batch;
                for (std::size_t k = 0; k < K && used + static_cast<long>(k) < s_.refine; ++k) {
                    RandomStream rng(seed, kRefineStreams + (el * 1000003 + static_cast<std::uint64_t>(it)) * K + k);
                    Ramps c = cur;
                    for (std::size_t q = 0; q < c.p.size(); ++q) {
                        const double w = box.hi[q] - box.lo[q];
                        c.p[q] = std::clamp(c.p[q] + rng.uniform(-step, step) * w, box.lo[q], box.hi[q]);
                    }
                    decode(c);
                    batch.push_back(std::move(c));
                }
                std::vector<std::vector<double>> xs;
                for (const Ramps& c : batch) xs.push_back(c.layout);
                used += static_cast<long>(xs.size());
                const auto results = ev.evaluate(xs);
                const int pick = best_improvement(results, cur.e);
                if (pick >= 0) {
                    cur = std::move(batch[static_cast<std::size_t>(pick)]);
                    cur.e = *results[static_cast<std::size_t>(pick)];
                    idle = 0;
                } else if (++idle >= s_.patience) {
                    step *= 0.5;
                    idle = 0;
                }
            }
            if (!best || better(cur, *best)) best = std::move(cur);
        }
    }
    // Phase 3: the path-guided polish from the best layout (the given medium's if no ramp
    // layout beats it: every phase accepts only what the evaluator's own order calls best).
    if (ev.stopped()) return;
    if (best && best->e.feasible && (!first->feasible || best->e.fitness > first->fitness))
        path_guided_descent(ev, seed, 1, best->layout, best->e, s_.polish);
    else
        path_guided_descent(ev, seed, 1, space.start, *first, s_.polish);
}

}  // namespace droptort
