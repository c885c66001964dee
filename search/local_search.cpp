#include "search/local_search.hpp"

#include <algorithm>

#include "core/random_stream.hpp"
#include "search/acceptance.hpp"

namespace droptort {

const SettingsTable<LocalSearchSettings>& local_search_table() {
    using S = LocalSearchSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.real("step", &S::step, open_closed(0.0, 1.0), "every coordinate moves uniformly in +-step (box units)");
        t.real("touched_step", &S::touched_step, open_closed(0.0, 1.0),
               "the touched grain's move, uniform in +-touched_step per coordinate");
        t.integer("period", &S::period, 1, 1000000,
                  "every period-th iteration moves one grain the droplets touched instead of every grain");
        t.integer("batch", &S::batch, 1, 4096,
                  "K candidates per iteration, evaluated in parallel; the best improving one is accepted (1: the paper's)");
        return t;
    }();
    return table;
}

OptimizerSpec local_search_spec() {
    return table_spec<LocalSearch>(
        "local-search", "paper",
        "the paper's local search: perturb all grains, every 10th step one touched grain; accept increases (batch K in parallel)",
        "The paper's local search (Section 4): from the start layout, each iteration perturbs every grain by a small "
        "random displacement; every period-th iteration instead moves one grain among those the droplets touched in "
        "the current layout. A candidate is accepted only if it raises the objective. With a batch of K candidates "
        "per iteration, evaluated in parallel, the best improving one is accepted; K = 1 is exactly the paper's "
        "algorithm.",
        "M. Matyka, Pushing Droplet Through a Porous Medium, Transport in Porous Media (2021), Section 4",
        local_search_table());
}

void LocalSearch::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    std::vector<double> current = space.start;
    const auto first = ev.evaluate_start();
    if (!first) return;
    Evaluation cur = *first;
    // Accept-if-better reads nothing of an infeasible candidate but that it is one.
    const Evaluator::Shortcuts declared(ev, Evaluator::fitness_only());
    for (long it = 1; !ev.stopped(); ++it) {
        // Coordinates of the grains the droplets touched in the current layout.
        std::vector<std::size_t> touched_coords;
        for (std::size_t c = 0; c < space.size(); ++c)
            if (std::binary_search(cur.touched_grains.begin(), cur.touched_grains.end(), space.grain[c]))
                touched_coords.push_back(c);
        const bool move_one = it % s_.period == 0 && !touched_coords.empty();
        std::vector<std::vector<double>> batch(static_cast<std::size_t>(s_.batch), current);
        for (int k = 0; k < s_.batch; ++k) {
            // Stream per (iteration, candidate): the same candidates whatever the threads.
            RandomStream rng(seed, 1 + static_cast<std::uint64_t>(it) * static_cast<std::uint64_t>(s_.batch) + k);
            std::vector<double>& x = batch[static_cast<std::size_t>(k)];
            if (move_one) {
                const int g = space.grain[touched_coords[rng.below(touched_coords.size())]];
                for (std::size_t c : touched_coords)
                    if (space.grain[c] == g) x[c] += rng.uniform(-s_.touched_step, s_.touched_step);
            } else {
                for (double& v : x) v += rng.uniform(-s_.step, s_.step);
            }
        }
        const auto results = ev.evaluate(batch);
        const int pick = best_improvement(results, cur);
        if (pick >= 0) {
            current = batch[static_cast<std::size_t>(pick)];
            cur = *results[static_cast<std::size_t>(pick)];
        }
    }
}

}  // namespace droptort
