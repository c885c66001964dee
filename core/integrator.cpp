#include "core/integrator.hpp"

#include "core/constraints.hpp"

namespace droptort {

ForceReport verlet_step(const SimParams& p, const GrainGrid* grid, Broadphase mode, Droplet& d,
                        std::uint8_t* touched) {
    const int n = d.n();
    const double h = 0.5 * p.dt / p.point_mass;
    for (int i = 0; i < n; ++i) {
        d.vx[i] += h * d.fx[i];
        d.vy[i] += h * d.fy[i];
        d.x[i] += p.dt * d.vx[i];
        d.y[i] += p.dt * d.vy[i];
    }
    apply_stretch_constraints(p, d);
    if (grid) resolve_collisions(p, *grid, mode, d, touched);
    // The damping term sees the half-step velocities, as velocity Verlet prescribes.
    const ForceReport rep = compute_forces(p, d);
    for (int i = 0; i < n; ++i) {
        d.vx[i] += h * d.fx[i];
        d.vy[i] += h * d.fy[i];
    }
    return rep;
}

}  // namespace droptort
