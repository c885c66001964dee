#pragma once
// The accept-if-better rule of the paper's local search (Section 4), shared by every search
// that evaluates K candidates per iteration and keeps the best improving one.
#include <optional>
#include <vector>

#include "objectives/evaluation.hpp"

namespace droptort {

// The index of the feasible candidate of highest fitness that beats 'current' (any feasible
// one if 'current' is infeasible), or -1. A stuck or failed droplet is never an improvement;
// ties keep the earlier candidate, so the choice does not depend on evaluation order.
inline int best_improvement(const std::vector<std::optional<Evaluation>>& results, const Evaluation& current) {
    int pick = -1;
    for (std::size_t k = 0; k < results.size(); ++k) {
        const auto& r = results[k];
        if (!r || !r->feasible) continue;
        const double bar = pick < 0 ? current.fitness : results[static_cast<std::size_t>(pick)]->fitness;
        if (r->fitness > bar || (pick < 0 && !current.feasible)) pick = static_cast<int>(k);
    }
    return pick;
}

}  // namespace droptort
