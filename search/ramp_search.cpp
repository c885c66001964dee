#include "search/ramp_search.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/medium.hpp"
#include "core/random_stream.hpp"
#include "objectives/chain_encoding.hpp"
#include "search/acceptance.hpp"

namespace droptort {

const SettingsTable<RampSearchSettings>& ramp_search_table() {
    using S = RampSearchSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("max_ramps", &S::max_ramps, 1, 64, "ramps per sampled layout: 1 ... max_ramps, uniform");
        t.integer("samples", &S::samples, 0, 100000000, "phase 1: random ramp layouts evaluated");
        t.integer("elites", &S::elites, 1, 1000, "phase 2: the best samples refined, one after another");
        t.integer("refine", &S::refine, 0, 100000000, "phase 2: evaluations per refined sample");
        t.real("ramp_step", &S::step, open_closed(0.0, 1.0),
               "phase 2: each ramp parameter moves uniformly in +-ramp_step x its box width");
        t.integer("patience", &S::patience, 1, 1000, "phase 2: iterations without improvement before ramp_step halves");
        t.real("switchbacks", &S::switchbacks, closed(0.0, 1.0),
               "phase 1, media with side walls: the share of samples that are switchbacks (legs from wall to wall, "
               "alternating direction; on media too dense for one row, thick legs of packed rows) instead of ramps");
        t.real("thick", &S::thick, closed(0.0, 1.0),
               "phase 1, periodic media whose visible grains, wound in one row, would leave channels narrower than "
               "1.25 grain diameters: the share of samples that are thick ramps (1 to 5 rows stacked) instead of ramps; "
               "media with side walls where one row would not: the share of the switchbacks that are thick (on "
               "denser ones all are)");
        t.boolean("interleave", &S::interleave,
                  "phases 1 and 2 in elites rounds (a share of the samples, then the best one not refined yet is "
                  "refined); false: every sample first, then the elites best refined");
        t.integer("race", &S::race, 0, 10000,
                  "phase 2, racing over the starts (a statistical saving, off at 0): a refinement candidate runs this "
                  "many of the objective's starts first, and the rest only if their value is at least (1 - "
                  "race_margin) x the refined layout's");
        t.real("race_margin", &S::race_margin, closed_open(0.0, 1.0),
               "phase 2, racing: how far below the refined layout's value a first round may fall and still run "
               "every start");
        // Phase 3 is the path-guided search with these settings; its batch is phases 1 and 2's too.
        t.include(path_guided_table(), &S::polish);
        return t;
    }();
    return table;
}

OptimizerSpec ramp_search_spec() {
    return table_spec<RampSearch>(
        "ramp-search", "structure",
        "random layouts of the ramps encoding, the best refined over their ramps, then polished path-guided over the grains",
        "Global search over a generative encoding, then local search over the grains. The layouts that carry a "
        "droplet furthest are coherent (ramps it rolls along, wound around the periodic box), and a coordinate-wise "
        "search almost never assembles them; among random layouts of the ramps encoding (straight downhill chains of "
        "the given grains, the porosity repaired by hiding grains under a ramp's head) a few in a thousand already "
        "are. Between side walls, where a ramp cannot wind around the box, a share `switchbacks` of the samples are "
        "switchbacks instead: legs from wall to wall that alternate direction and hand the droplet down; where the "
        "porosity keeps more grains visible than one ramp can wind without channels narrower than 1.25 grains, a share "
        "`thick` are thick ramps of 1 to 5 rows (between walls, the switchbacks' legs are packed rows, and elsewhere "
        "a share `thick` of the switchbacks are thick). Phase 1 "
        "samples random ramp layouts; phase 2 refines the best of them over their ramp parameters "
        "(accept-if-better, the step halved after `patience` idle iterations); phase 3, the path-guided search over "
        "the grains themselves, takes what is left of the budget. The phases' sizes are settings, not shares of the "
        "budget, so that a search resumed with a larger budget continues the one it was.",
        "", ramp_search_table());
}

RampSearch::RampSearch(RampSearchSettings s)
    : s_(s), polish_(make_optimizer("path-guided", path_guided_table().to_json(s_.polish))) {}

namespace {

// Streams of phases 1 and 2, far from the polish's (which start at 1).
constexpr std::uint64_t kSampleStreams = 3ull << 61;
constexpr std::uint64_t kRefineStreams = 5ull << 60;
// Whether sample i is a switchback or a thick ramp: its own stream, so that the ramp samples do
// not depend on the shares.
constexpr std::uint64_t kKindStreams = 7ull << 60;
constexpr int kThick = -1;            // Ramps::count of a thick ramp
constexpr int kThickSwitchback = -2;  // ... and of a thick switchback
// Thick ramps are sampled where one row's channels would be narrower than this many grain
// diameters (one_row_channel).
constexpr double kThickBelow = 1.25;

// The encoding's parameters of R ramps with their box (objectives/chain_encoding.hpp).
struct RampBox {
    std::vector<double> lo, hi;
};
template <int N>
RampBox box_of(const ParameterBox<N>& p) {
    return {{p.lo, p.lo + N}, {p.hi, p.hi + N}};
}
RampBox ramp_box(int ramps, double width, double height) {
    if (ramps == 0) return box_of(switchback_box(height));
    if (ramps == kThickSwitchback) return box_of(thick_switchback_box(height));
    if (ramps == kThick) return box_of(thick_ramp_box(width, height));
    RampBox b;
    for (int c = 0; c < ramps; ++c) {
        b.lo.insert(b.lo.end(), {0.0, 0.0, -std::numbers::pi, 0.5, 0.0});
        b.hi.insert(b.hi.end(), {width, height, 0.0, 1.5, 1.0});
    }
    return b;
}

// A candidate of phase 1 or 2: its ramp count (0: a switchback, kThick: a thick ramp,
// kThickSwitchback: a thick switchback), parameters and decoded layout.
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
        // Phases 1 and 2 keep the best by feasibility and fitness alone (better, best_improvement).
        const Evaluator::Shortcuts declared(ev, Evaluator::fitness_only());
        Medium base;
        base.domain.width = space.upper[grains.front().cx];
        base.domain.height = height;
        base.domain.periodic_x = space.periodic[grains.front().cx];
        for (const GrainCoords& g : grains) base.grains.push_back({space.start[g.cx], space.start[g.cy], g.r});
        const double porosity_floor = ramp_porosity_floor(ev.objective(), base);
        const auto decode = [&](Ramps& c) {
            const double gap = ev.objective().min_gap();
            const std::vector<double> xy =
                c.count == 0                  ? decode_switchbacks(base, c.p, porosity_floor, gap)
                : c.count == kThick           ? decode_thick_ramp(base, c.p, porosity_floor, gap)
                : c.count == kThickSwitchback ? decode_thick_switchbacks(base, c.p, porosity_floor, gap)
                                              : decode_ramps(base, c.count, c.p, porosity_floor, gap);
            c.layout = space.start;
            for (std::size_t g = 0; g < grains.size(); ++g) {
                c.layout[grains[g].cx] = xy[2 * g];
                c.layout[grains[g].cy] = xy[2 * g + 1];
            }
        };
        // A batch's decoding (a few exact union areas per candidate: the repair's bisection) in
        // parallel when the savings allow; each candidate's layout depends on it alone.
        const auto decode_all = [&](std::vector<Ramps>& batch) {
            if (!ev.savings().parallel_decode) {
                for (Ramps& c : batch) decode(c);
                return;
            }
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batch.size(), 1),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t k = r.begin(); k != r.end(); ++k) decode(batch[k]);
                              });
        };
        const auto better = [](const Ramps& a, const Ramps& b) {  // feasible first, then fitness
            if (a.e.feasible != b.e.feasible) return a.e.feasible;
            return a.e.fitness > b.e.fitness;
        };
        const std::size_t K = static_cast<std::size_t>(s_.polish.batch);
        // The samples that are not ramps: switchbacks between walls, and where one row of the
        // visible grains would wind (or zigzag) too tightly, thick ramps or thick switchbacks;
        // elsewhere the samples are what they were without them. The ratio depends on the
        // porosity alone, nearly (windings go as 1/r, the grain as r): from 1.4 to 1.6 at porosity
        // 0.7 (the default media, which it leaves alone), 0.8 to 1.0 at 0.6, 0.5 to 0.65 at 0.5.
        // Between walls a one-row leg also ends in an opening and adds its slope's drop, so one-row
        // switchbacks can leave no channel a droplet passes even where the ratio is above the bound
        // (porosity 0.7 with 284 grains: nearly every sample infeasible or stuck); there a share
        // `thick` of them are thick switchbacks, whose leg count and channel are parameters.
        const bool periodic = base.domain.periodic_x;
        const bool dense = one_row_channel(base, porosity_floor) < kThickBelow;
        const double other_share = periodic ? (dense ? s_.thick : 0.0) : s_.switchbacks;
        const double thick_share = periodic || dense ? 1.0 : s_.thick;  // of the other samples
        const int other_kind = periodic ? kThick : kThickSwitchback;
        // Phase 1: random ramp layouts [from, to), K per batch, appended to 'pool' as evaluated.
        const auto sample = [&](long from, long to, std::vector<Ramps>& pool) {
            for (long i = from; i < to && !ev.stopped();) {
                std::vector<Ramps> batch;
                for (; batch.size() < K && i < to; ++i) {
                    RandomStream rng(seed, kSampleStreams + static_cast<std::uint64_t>(i));
                    Ramps c;
                    RandomStream kind(seed, kKindStreams + static_cast<std::uint64_t>(i));
                    const bool other = other_share > 0.0 && kind.uniform() < other_share;
                    const int other_count = thick_share >= 1.0 || kind.uniform() < thick_share ? other_kind : 0;
                    c.count = other ? other_count : 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(s_.max_ramps)));
                    const RampBox box = ramp_box(c.count, base.domain.width, height);
                    for (std::size_t k = 0; k < box.lo.size(); ++k) c.p.push_back(rng.uniform(box.lo[k], box.hi[k]));
                    if (other) {
                        batch.push_back(std::move(c));
                        continue;
                    }
                    double total = 0.0;  // every grain taken: the weights scaled to sum 1
                    for (int r = 0; r < c.count; ++r) total += c.p[static_cast<std::size_t>(r * kRampParameters + 4)];
                    for (int r = 0; r < c.count; ++r) {
                        double& w = c.p[static_cast<std::size_t>(r * kRampParameters + 4)];
                        w = total > 0.0 ? w / total : 1.0 / c.count;
                    }
                    batch.push_back(std::move(c));
                }
                decode_all(batch);
                std::vector<std::vector<double>> xs;
                for (const Ramps& c : batch) xs.push_back(c.layout);
                const auto results = ev.evaluate(xs);
                for (std::size_t k = 0; k < batch.size(); ++k) {
                    if (!results[k]) continue;
                    batch[k].e = *results[k];
                    pool.push_back(std::move(batch[k]));
                }
            }
        };
        // Phase 2: accept-if-better over the ramp parameters of elite number 'el' (its streams).
        // Its candidates do not resume from the refined layout's droplets (Evaluator::moves_of):
        // a move perturbs every ramp parameter, so nearly every grain moves and a droplet meets a
        // changed grain where it meets its first grain. Measured on 800 refinement evaluations of
        // the default medium (one thread, 3 alternating pairs): 2.5% of the lane steps resumed,
        // and the recording made the run 1.05 times as long.
        const auto refine = [&](std::uint64_t el, Ramps cur) {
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
                    batch.push_back(std::move(c));
                }
                decode_all(batch);
                std::vector<std::vector<double>> xs;
                for (const Ramps& c : batch) xs.push_back(c.layout);
                used += static_cast<long>(xs.size());
                // Racing: candidates whose first round of starts falls well below the refined
                // layout are rejected on it (accept-if-better would reject nearly all of them).
                std::optional<Evaluator::Shortcuts> racing;
                if (s_.race > 0 && cur.e.feasible) {
                    EvaluationShortcuts r = ev.shortcuts();
                    r.race_starts = s_.race;
                    r.race_below = (1.0 - s_.race_margin) * cur.e.fitness;
                    racing.emplace(ev, r);
                }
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
        };
        if (s_.interleave) {
            // Round r: the r-th share of the samples, then the best sample not yet refined (ties:
            // the earlier) is refined; at any budget the search has refined what it sampled so far.
            std::vector<Ramps> pool;
            std::vector<bool> refined;
            const long rounds = s_.elites;
            for (long r = 0; r < rounds && !ev.stopped(); ++r) {
                sample(s_.samples * r / rounds, s_.samples * (r + 1) / rounds, pool);
                refined.resize(pool.size(), false);
                std::size_t pick = pool.size();
                for (std::size_t i = 0; i < pool.size(); ++i)
                    if (!refined[i] && (pick == pool.size() || better(pool[i], pool[pick]))) pick = i;
                if (pick == pool.size() || ev.stopped()) break;
                refined[pick] = true;
                refine(static_cast<std::uint64_t>(r), pool[pick]);
            }
        } else {
            // Every sample first, the `elites` best kept (ties: the earlier), then each refined.
            std::vector<Ramps> pool;
            sample(0, s_.samples, pool);
            std::stable_sort(pool.begin(), pool.end(), better);
            if (pool.size() > static_cast<std::size_t>(s_.elites)) pool.resize(static_cast<std::size_t>(s_.elites));
            for (std::size_t el = 0; el < pool.size() && !ev.stopped(); ++el) refine(el, pool[el]);
        }
    }
    // Phase 3: the path-guided polish from the best layout (the given medium's if no ramp
    // layout beats it: every phase accepts only what the evaluator's own order calls best).
    if (ev.stopped()) return;
    if (best && best->e.feasible && (!first->feasible || best->e.fitness > first->fitness))
        polish_->run_from(ev, seed, best->layout, best->e);
    else
        polish_->run_from(ev, seed, space.start, *first);
}

}  // namespace droptort
