#include "search/local_search.hpp"

#include <algorithm>

#include "core/random_stream.hpp"
#include "search/acceptance.hpp"

namespace droptort {

nlohmann::json LocalSearch::settings() const {
    return {{"step", s_.step}, {"touched_step", s_.touched_step}, {"period", s_.period}, {"batch", s_.batch}};
}

void LocalSearch::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    std::vector<double> current = space.start;
    const auto first = ev.evaluate_start();
    if (!first) return;
    Evaluation cur = *first;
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
