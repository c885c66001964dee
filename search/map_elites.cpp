#include "search/map_elites.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/random_stream.hpp"

namespace droptort {

const SettingsTable<MapElitesSettings>& map_elites_table() {
    using S = MapElitesSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("batch", &S::batch, 1, 4096, "candidates per iteration, evaluated in parallel");
        t.integer("bins", &S::bins, 1, 1000, "cells per descriptor (the archive has bins x bins cells)");
        t.integer("touched_max", &S::touched_max, 0, 1000000,
                  "top of the touched-grains axis (0: the number of grains, at most 64)");
        t.real("porosity_range", &S::porosity_range, open_closed(0.0, 1.0),
               "half width of the porosity axis around the start layout's porosity");
        t.include(path_guided_moves_table(), &S::moves);
        return t;
    }();
    return table;
}

OptimizerSpec map_elites_spec() {
    return table_spec<MapElites>(
        "map-elites", "structure",
        "MAP-Elites archive over (grains touched, porosity) with path-guided variation; exports the archive",
        "A quality-diversity archive: a grid over two behaviour descriptors, the number of grains the droplets touched "
        "and the layout's porosity, each cell keeping the best feasible layout that falls into it. Parents are drawn "
        "uniformly from the filled cells and varied by the path-guided moves, so layouts unlike the best survive as "
        "stepping stones instead of being discarded by an accept-if-better rule. The archive is written beside "
        "best.json (archive.json, archive.png).",
        "J.-B. Mouret, J. Clune, Illuminating search spaces by mapping elites, arXiv:1504.04909 (2015)",
        map_elites_table());
}

nlohmann::json MapElites::archive() const {
    nlohmann::json elites = nlohmann::json::array();
    for (const Elite& e : elites_)
        elites.push_back({{"cell", e.cell},
                          {"touched", e.touched},
                          {"porosity", e.porosity},
                          {"evaluation", e.evaluation},
                          {"value", e.value},
                          {"layout", e.layout}});
    return {{"axes",
             {{{"name", "touched"}, {"lo", 0.0}, {"hi", touched_max_}, {"bins", s_.bins}},
              {{"name", "porosity"},
               {"lo", phi0_ - s_.porosity_range},
               {"hi", phi0_ + s_.porosity_range},
               {"bins", s_.bins}}}},
            {"elites", elites}};
}

void MapElites::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    double height = 0.0;
    const std::vector<GrainCoords> grains = grain_coords(space, height);
    elites_.clear();
    const auto first = ev.evaluate_start();
    if (!first) return;
    phi0_ = first->porosity;
    touched_max_ = s_.touched_max > 0 ? s_.touched_max : grains.empty() ? 64.0 : static_cast<double>(grains.size());
    const int bins = s_.bins;
    auto bin = [bins](double v, double lo, double hi) {
        const double f = (v - lo) / (hi - lo);
        return std::clamp(static_cast<int>(std::floor(f * bins)), 0, bins - 1);
    };
    struct Cell {
        Elite elite;
        Evaluation e;
        std::vector<std::vector<PathPoint>> paths;  // probed when first chosen for a relocation
        bool probed = false;
    };
    std::map<int, Cell> archive;  // ordered by cell: parent choice does not depend on insertion order
    auto cell_of = [&](const Evaluation& e) {
        const double t = static_cast<double>(e.touched_grains.size());
        return bin(t, 0.0, touched_max_) * bins + bin(e.porosity, phi0_ - s_.porosity_range, phi0_ + s_.porosity_range);
    };
    // Whether (x, e) became its cell's elite.
    auto offer = [&](const std::vector<double>& x, const Evaluation& e, long index) {
        if (!e.feasible) return false;  // a stuck or failed layout is never an elite
        const double t = static_cast<double>(e.touched_grains.size());
        const int cell = cell_of(e);
        auto it = archive.find(cell);
        if (it != archive.end() && !(e.fitness > it->second.e.fitness)) return false;
        Cell c;
        c.elite = {cell, t, e.porosity, index, e.value, x};
        c.e = e;
        archive[cell] = std::move(c);
        return true;
    };
    offer(space.start, *first, ev.count());
    // Only feasible candidates enter the archive, and only their paths are read: the
    // evaluation records them, and a new elite keeps its recording instead of a later probe.
    const int every = grains.empty() ? 0 : s_.moves.path_every;
    const Evaluator::Shortcuts declared(ev, Evaluator::fitness_only(every));
    for (long it = 1; !ev.stopped(); ++it) {
        std::vector<std::vector<double>> batch;
        for (int k = 0; k < s_.batch; ++k) {
            // Stream per (iteration, candidate): the same candidates whatever the threads.
            RandomStream rng(seed, 1 + static_cast<std::uint64_t>(it) * static_cast<std::uint64_t>(s_.batch) + k);
            std::vector<double> x = space.start;
            const Evaluation* parent_e = &*first;
            const std::vector<std::vector<PathPoint>>* paths = nullptr;
            if (!archive.empty()) {
                auto p = archive.begin();
                std::advance(p, static_cast<long>(rng.below(archive.size())));
                Cell& c = p->second;
                if (!grains.empty() && !c.probed) {
                    c.paths = ev.probe_paths(c.elite.layout, s_.moves.path_every);
                    c.probed = true;
                }
                x = c.elite.layout;
                parent_e = &c.e;
                paths = &c.paths;
            }
            static const std::vector<std::vector<PathPoint>> none;
            path_guided_variation(x, space, grains, height, paths ? *paths : none, parent_e->touched_grains, s_.moves,
                                  rng);
            batch.push_back(std::move(x));
        }
        const long before = ev.count();
        const auto results = ev.evaluate(batch);
        for (std::size_t k = 0; k < batch.size(); ++k) {
            if (!results[k] || !offer(batch[k], *results[k], before + 1 + static_cast<long>(k))) continue;
            // The paths a probe of it would give, if the evaluation recorded them.
            if (const auto* rec = every > 0 ? ev.recorded_paths(k, every) : nullptr) {
                Cell& c = archive[cell_of(*results[k])];
                c.paths = *rec;
                c.probed = true;
            }
        }
    }
    for (auto& [cell, c] : archive) elites_.push_back(std::move(c.elite));
}

}  // namespace droptort
