#pragma once
// Droplet-grain collisions (Section 3 of the paper): penalty spring, projection, reflection.
#include <cstdint>

#include "core/droplet.hpp"
#include "core/grain_grid.hpp"
#include "core/sim_params.hpp"

namespace droptort {

enum class Broadphase {
    grid,        // candidates from the point's grid cell (the kernel)
    brute_force  // every grain and image (reference for tests and the benchmark)
};

// For every point inside a grain: a zero-rest-length penalty force k_pen·depth·n̂ (stored in
// d.px, d.py for the next force evaluation), projection onto the grain surface, and
// reflection of an inward normal velocity. touched[g] is set for every grain g hit.
// Without periodicity the side walls at x = 0 and x = W project and reflect the same way.
void resolve_collisions(const SimParams& p, const GrainGrid& grid, Broadphase mode, Droplet& d,
                        std::uint8_t* touched);

}  // namespace droptort
