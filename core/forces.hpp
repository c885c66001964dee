#pragma once
// Force kernels (docs/model.md#the-droplet-model): gravity, damped springs (Eq. 2), ideal-gas pressure (Eqs. 3-5),
// plus the collision penalty forces left by the last collision pass.
#include "core/droplet.hpp"
#include "core/sim_params.hpp"

namespace droptort {

// Enclosed area by Gauss' theorem, V = Σ x_mid,i n_x,i l_i (Eq. 4): the shoelace area,
// positive for a counter-clockwise ring.
double ring_area(const Droplet& d);

struct ForceReport {
    double area = 0.0;     // enclosed area before clamping
    bool clamped = false;  // the pressure used the clamp instead of the area
};

// Overwrites d.fx, d.fy with gravity + springs + pressure + penalty. Velocities are the
// half-step velocities of velocity Verlet, so the damping term uses them.
ForceReport compute_forces(const SimParams& p, Droplet& d);

// The interface's tension: mean over the springs of |ks (d - d0) + kd (v_i - v_j)·r̂|, the
// spring force along the ring (the sigma of the Bond number, Eq. 10). For recordings only.
double mean_spring_tension(const SimParams& p, const Droplet& d);

}  // namespace droptort
