#pragma once
// The droplet's hot state: a closed counter-clockwise ring of np equal masses, as plain
// arrays (structure of arrays). Sized once at creation; a step allocates nothing.
#include <vector>

#include "core/sim_params.hpp"

namespace droptort {

struct Droplet {
    std::vector<double> x, y;    // positions (x is not wrapped: the path stays continuous)
    std::vector<double> vx, vy;  // velocities
    std::vector<double> fx, fy;  // forces of the last evaluation
    std::vector<double> px, py;  // collision penalty forces, used by the next force evaluation
    std::vector<double> d0;      // rest length of spring i (point i to point i+1)
    std::vector<double> half_lmax;  // (1 + max_stretch) d0 / 2: the constraint's precomputed limit
    std::vector<double> lmax2;      // ((1 + max_stretch) d0)^2
    int n() const { return static_cast<int>(x.size()); }
};

// A round ring of radius R0 centred at (cx, cy), at rest; d0 from the initial geometry.
Droplet make_droplet(const SimParams& p, double cx, double cy);

}  // namespace droptort
