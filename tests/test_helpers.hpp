#pragma once
// Small builders shared by the tests.
#include <vector>

#include "core/media_generators.hpp"
#include "core/medium.hpp"
#include "objectives/tortuosity_objective.hpp"

namespace droptort::test {

inline Medium medium_of(std::vector<Grain> grains, bool periodic = true) {
    Medium m;
    m.domain.periodic_x = periodic;
    m.grains = std::move(grains);
    return m;
}

inline Medium random_medium(double porosity, std::uint64_t seed, double radius = 0.05,
                            bool overlapping = true) {
    MediumSpec s;
    s.porosity = porosity;
    s.seed = seed;
    s.radius = radius;
    s.overlapping = overlapping;
    return generate_medium(s);
}

// The paper's objective: T of the one droplet from the middle start.
inline ObjectiveSettings single_objective() {
    ObjectiveSettings s;
    s.kind = "single";
    return s;
}

// The robust objective with K starts at the middle and M across the inlet (the defaults are
// the default search's, 16 + 16; tests that need fewer say so).
inline ObjectiveSettings robust_objective(int starts, int inlet_starts = 0) {
    ObjectiveSettings s;
    s.starts = starts;
    s.inlet_starts = inlet_starts;
    return s;
}

}  // namespace droptort::test
