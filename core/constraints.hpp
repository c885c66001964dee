#pragma once
// Provot (1995) inverse-dynamics constraint: no spring longer than (1 + max_stretch) d0.
#include "core/droplet.hpp"
#include "core/sim_params.hpp"

namespace droptort {

// constraint_passes Gauss-Seidel passes in spring order; each over-long spring is shortened
// to the limit by moving both ends symmetrically, and their velocities get Δx / dt.
void apply_stretch_constraints(const SimParams& p, Droplet& d);

}  // namespace droptort
