#include "search/random_search.hpp"

#include "core/random_stream.hpp"

namespace droptort {

const SettingsTable<RandomSearchSettings>& random_search_table() {
    using S = RandomSearchSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("batch", &S::batch, 1, 4096, "layouts drawn and evaluated in parallel per round");
        return t;
    }();
    return table;
}

OptimizerSpec random_search_spec() {
    return table_spec<RandomSearch>(
        "random-search", "baseline", "baseline: random layouts of the same grains",
        "A baseline: after the start layout, layouts of the same grains with every coordinate uniform in its bounds "
        "(x across the periodic width, y in [0, H]), independently. What any method must beat.",
        "", random_search_table());
}

void RandomSearch::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    // The start layout first, so the baseline never reports less than where it began.
    if (!ev.evaluate_start()) return;
    for (std::uint64_t round = 0; !ev.stopped(); ++round) {
        std::vector<std::vector<double>> batch(static_cast<std::size_t>(s_.batch));
        for (int k = 0; k < s_.batch; ++k) {
            RandomStream rng(seed, 1 + round * static_cast<std::uint64_t>(s_.batch) + k);
            auto& x = batch[static_cast<std::size_t>(k)];
            for (std::size_t c = 0; c < space.size(); ++c) x.push_back(rng.uniform(space.lower[c], space.upper[c]));
        }
        ev.evaluate(batch);
    }
}

}  // namespace droptort
