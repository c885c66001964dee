#pragma once
// Constructive beam search: grows a layout top-down instead of perturbing it as a whole. A
// droplet's path up to time t depends only on the grains it met before t, so a structure can
// be built grain by grain at the front of the path: every grain starts parked (stacked on the
// bottom edge at x = 0, where it covers almost nothing), and each round takes the next parked
// grain and places it, in each of C ways, just under the droplets' recorded paths a little
// below the lowest grain placed so far, ahead of the motion there (path_guided.hpp). The B
// partial layouts of highest objective value survive the round. Construction ends when no
// grain is left or every child would push the porosity below its tolerance band; after
// `constructions` such builds (each from fresh random streams), the path-guided local search
// polishes the best feasible layout for the rest of the budget.
#include "search/optimizer.hpp"
#include "search/path_guided.hpp"
#include "search/registry.hpp"

namespace droptort {

struct BeamSettings {
    int beam = 4;           // B partial layouts kept per round
    int children = 6;       // C placements tried per partial layout and round
    double window = 0.15;   // path points up to this far below the lowest placed grain ...
    double above = 0.03;    // ... and this far above it are where the next grain may go
    int constructions = 2;  // top-down builds before the polish
    double overlap = 0.8;   // a placed grain's centre keeps this x (r_i + r_j) from every placed one
    int tries = 8;          // placements drawn per child until one keeps that distance
    PathGuidedSettings polish;  // the path-guided local search afterwards (and the placements' ahead / droplet_radius / path_every)
};

const SettingsTable<BeamSettings>& beam_table();
OptimizerSpec beam_spec();

class BeamSearch final : public Optimizer {
public:
    explicit BeamSearch(BeamSettings s);
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "beam"; }
    nlohmann::json settings() const override { return beam_table().to_json(s_); }

private:
    BeamSettings s_;
    std::unique_ptr<Optimizer> polish_;  // the registered path-guided search
};

}  // namespace droptort
