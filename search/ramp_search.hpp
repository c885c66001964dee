#pragma once
// Ramp search: global search over a generative encoding, then local search over the grains.
// The layouts that carry a droplet furthest are coherent (ramps it rolls along, wrapping around
// the periodic box), and a coordinate-wise search almost never assembles them; but among random
// layouts of the ramps encoding (objectives/chain_encoding.hpp: straight downhill chains of the
// given grains, porosity repaired by hiding grains under a ramp's head) a few in a thousand
// already are such structures. Three phases, each from the best of the one before:
//   1. sample: `samples` random ramp layouts, 1 ... max_ramps ramps with every grain taken
//      (their weights drawn and scaled to sum 1), the rest of each ramp's parameters uniform in
//      the encoding's box; between side walls, where a ramp cannot wind around the box, a share
//      `switchbacks` of the samples are switchbacks instead (legs from wall to wall that alternate
//      direction, objectives/chain_encoding.hpp), drawn in their own box; on a periodic medium
//      whose visible grains, wound in one row from top to bottom, would leave channels narrower
//      than 1.25 grain diameters between the windings, a share `thick` are thick ramps instead (1 to 5 rows
//      stacked: fewer windings, wider channels), drawn in theirs; on such a medium with side
//      walls the switchbacks are thick (legs of packed rows, objectives/chain_encoding.hpp), and
//      between walls elsewhere a share `thick` of them are (a one-row leg also ends in an opening
//      and drops by its slope, so many one-row legs can leave no channel a droplet passes);
//   2. refine: from each of the `elites` best samples in turn, accept-if-better over the ramp
//      parameters (K candidates per iteration, each parameter moved uniformly in +-step x its box
//      width, the step halved after `patience` iterations without improvement), `refine`
//      evaluations per elite;
//   3. polish: the path-guided local search over the grains themselves for the rest of the
//      budget, with the search's own porosity constraint (the given medium's, not the ramps').
//      It raises the objective but fits the objective's own starts: 90 grain coordinates can
//      steer a few dozen chaotic paths one by one, 15 ramp parameters cannot. Held out, the
//      refined ramps alone did better (results/search/README.md), so the defaults and configs
//      size phases 1 and 2 to the whole budget and the polish only takes what is left over.
// The phases' sizes are settings, not shares of the budget, so that a search resumed with a
// larger budget continues the one it was. So that a search stopped at any budget has refined
// what it sampled, phases 1 and 2 run interleaved by default, in `elites` rounds: round r draws
// the r-th share of the samples, then refines the best sample not refined yet. The default sizes
// fill ten minutes on 2 cores (3 000 + 12 x 1 500 evaluations); the default budget of 3 000
// evaluations stops in round 2. interleave false runs every sample first and refines the
// `elites` best after (the order results/search's runs used).
// The decoded layouts are ordinary layouts of the search space, so the trace, best.json and
// --resume are the evaluator's as for every optimizer. Over a space without grain coordinates
// (an encoding, a subspace of some grains) phases 1 and 2 are skipped: the encoding needs every
// grain of the medium.
#include "search/optimizer.hpp"
#include "search/path_guided.hpp"
#include "search/registry.hpp"

namespace droptort {

struct RampSearchSettings {
    int max_ramps = 3;      // ramps per sampled layout: 1 ... max_ramps (uniform)
    long samples = 3000;    // phase 1 evaluations
    int elites = 12;        // samples refined in phase 2 (3 000 + 12 x 1 500 = 21 000: 400-480 s on 2 cores
                            // for results/search's objective, results/search-rerun)
    long refine = 1500;     // phase 2 evaluations per elite
    double step = 0.05;     // phase 2 move, as a fraction of each parameter's box width
    int patience = 4;       // iterations without improvement before the step halves
    double switchbacks = 0.5;  // media with side walls: the share of phase 1's samples that are switchbacks
    double thick = 0.5;        // periodic media too dense for one row: the share that are thick ramps;
                               // walls that one row fits: the share of the switchbacks that are thick
    bool interleave = true; // phases 1 and 2 in `elites` rounds (see above); false: all samples first
    int race = 0;              // phase 2: starts in a racing first round (0: no racing)
    double race_margin = 0.1;  // ... a candidate whose first round is below (1 - this) x the elite's value is rejected
    PathGuidedSettings polish;  // phase 3 (its batch is phase 1's and 2's too)
};

const SettingsTable<RampSearchSettings>& ramp_search_table();
OptimizerSpec ramp_search_spec();

class RampSearch final : public Optimizer {
public:
    explicit RampSearch(RampSearchSettings s);
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "ramp-search"; }
    nlohmann::json settings() const override { return ramp_search_table().to_json(s_); }

private:
    RampSearchSettings s_;
    std::unique_ptr<Optimizer> polish_;  // phase 3: the registered path-guided search
};

}  // namespace droptort
