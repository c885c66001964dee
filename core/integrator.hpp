#pragma once
// Velocity Verlet (kick-drift-kick) with the paper's step order (docs/model.md#the-droplet-model):
// half kick + drift -> constraints -> collisions -> forces -> half kick.
#include <cstdint>

#include "core/collisions.hpp"
#include "core/droplet.hpp"
#include "core/forces.hpp"
#include "core/grain_grid.hpp"
#include "core/sim_params.hpp"

namespace droptort {

// Advances d by one time step. d.fx/fy must hold the forces of the current state (call
// compute_forces once before the first step). grid may be null (no grains, no walls).
ForceReport verlet_step(const SimParams& p, const GrainGrid* grid, Broadphase mode, Droplet& d,
                        std::uint8_t* touched);

}  // namespace droptort
