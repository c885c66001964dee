#pragma once
// How one droplet's traversal is measured and how it ends (docs/model.md#measurements), shared by the scalar
// loop (simulate_droplet) and the batch kernel's driver so that both fill DropletResult with
// the same fields, the same arithmetic and the same text. The batch kernel repeats the
// per-step arithmetic of these functions lane by lane (core/batch_kernel.inl); a change here
// must be mirrored there (tests/test_batch_kernel.cpp compares the two bit for bit).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/droplet.hpp"
#include "core/droplet_result.hpp"
#include "core/sim_params.hpp"

namespace droptort {

// Why a traversal ended; the numbers are the batch kernel's per-lane stop codes.
enum class Stop : int {
    running = 0,
    non_finite = 1,   // failed: NaN or infinity in the area or the centre of mass
    blow_up = 2,      // failed: area above blowup_area * pi R0^2
    exited = 3,       // centre below y = 0
    no_progress = 4,  // stuck: no descent of stuck_drop within stuck_window
    time_cap = 5,     // stuck: max_time reached
};

// Length of the part of segment a -> b with 0 <= y <= H.
inline double clipped_length(double ax, double ay, double bx, double by, double H) {
    const double dx = bx - ax, dy = by - ay;
    const double len = std::sqrt(dx * dx + dy * dy);
    const bool a_in = ay >= 0.0 && ay <= H, b_in = by >= 0.0 && by <= H;
    if (a_in && b_in) return len;
    if (dy == 0.0) return 0.0;
    // Parameter range of the segment inside the band.
    double t0 = (0.0 - ay) / dy, t1 = (H - ay) / dy;
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, 1.0);
    return t1 > t0 ? len * (t1 - t0) : 0.0;
}

inline void centre_of_mass(const Droplet& d, double& cx, double& cy) {
    double sx = 0.0, sy = 0.0;
    const int n = d.n();
    for (int i = 0; i < n; ++i) {
        sx += d.x[i];
        sy += d.y[i];
    }
    cx = sx / n;
    cy = sy / n;
}

// The compact path's last point (SimOptions::path_every): the last path sample (sx, sy) at
// the final step, unless the path already ends with that step.
inline void end_compact_path(std::vector<PathPoint>& path, long steps, double dt, double sx, double sy) {
    const double t = static_cast<double>(steps) * dt;
    if (path.empty() || path.back().t != t) path.push_back({t, sx, sy});
}

// Fills status, reason, steps, sim_time, path_length, tortuosity, area_min/max and
// touched_grains (from touched[0 .. grains)) of a traversal that ended with 'stop' after
// 'steps' steps. area_min/max are +-infinity when the centre never was inside the medium.
// res.pressure_clamps must be set: a clamp on every step makes the run failed.
void finish_result(DropletResult& res, Stop stop, long steps, double path, double area_min,
                   double area_max, const std::uint8_t* touched, std::size_t grains,
                   const SimParams& p, double H);

}  // namespace droptort
