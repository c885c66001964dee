#pragma once
// MAP-Elites (Mouret & Clune 2015), a quality-diversity archive: a grid over two behaviour
// descriptors, each cell keeping the best feasible layout that falls into it. Parents are drawn
// uniformly from the filled cells, so layouts unlike the best (more or fewer grains in the
// droplets' way, porosity at either end of its tolerance band) survive as stepping stones
// instead of being discarded by an accept-if-better rule.
//
// Descriptors (both read from the evaluation, so a resumed search rebuilds the same archive):
//   touched   the number of grains the droplets touched, over [0, touched_max]
//   porosity  the layout's porosity, over [phi_start - porosity_range, phi_start + porosity_range]
// Variation uses what the simulation tells: a path-guided relocation (an untouched grain put
// under the parent's recorded paths, see path_guided.hpp), a touched grain moved, or every
// coordinate jittered (the only move in an encoded space).
#include <vector>

#include "search/optimizer.hpp"
#include "search/path_guided.hpp"
#include "search/registry.hpp"

namespace droptort {

struct MapElitesSettings {
    int batch = 8;                 // candidates per iteration, evaluated in parallel
    int bins = 12;                 // cells per descriptor
    int touched_max = 0;           // top of the touched axis (0: the number of grains, or 64)
    double porosity_range = 0.02;  // half width of the porosity axis around the start's
    // The variation: relocate / touched / jitter (moves.batch unused), with a wider jitter
    // than path-guided's (parents far from each other need larger steps).
    PathGuidedSettings moves = [] {
        PathGuidedSettings m;
        m.step = 0.01;
        return m;
    }();
};

const SettingsTable<MapElitesSettings>& map_elites_table();
OptimizerSpec map_elites_spec();

struct Elite {
    int cell = 0;                    // row-major: touched bin * bins + porosity bin
    double touched = 0.0, porosity = 0.0;
    long evaluation = 0;             // the evaluation that put it there
    double value = 0.0;
    std::vector<double> layout;      // in the objective's coordinates
};

class MapElites final : public Optimizer {
public:
    explicit MapElites(MapElitesSettings s) : s_(s) {}
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "map-elites"; }
    nlohmann::json settings() const override { return map_elites_table().to_json(s_); }
    nlohmann::json archive() const override;
    const std::vector<Elite>& elites() const { return elites_; }  // after run(), in cell order

private:
    MapElitesSettings s_;
    std::vector<Elite> elites_;
    double touched_max_ = 0.0, phi0_ = 0.0;
};

}  // namespace droptort
