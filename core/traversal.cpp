#include "core/traversal.hpp"

#include <string>

namespace droptort {

void finish_result(DropletResult& res, Stop stop, long steps, double path, double area_min,
                   double area_max, const std::uint8_t* touched, std::size_t grains,
                   const SimParams& p, double H) {
    switch (stop) {
        case Stop::exited:
            res.status = Status::exited;
            res.reason.clear();
            break;
        case Stop::non_finite:
            res.status = Status::failed;
            res.reason = "non-finite state at step " + std::to_string(steps);
            break;
        case Stop::blow_up:
            res.status = Status::failed;
            res.reason = "blow-up: enclosed area above blowup_area * pi R0^2 at step " +
                         std::to_string(steps);
            break;
        case Stop::no_progress:
            res.status = Status::stuck;
            res.reason = "no progress: centre did not descend " + std::to_string(p.stuck_drop) +
                         " within " + std::to_string(p.stuck_window) + " time units";
            break;
        case Stop::time_cap:
        case Stop::running:  // not reached: a traversal always ends by one of the above
            res.status = Status::stuck;
            res.reason = "time cap max_time reached";
            break;
    }
    // The clamp standing in for the enclosed area on every step means the ring never had a
    // proper area (collapsed or inverted from the start): its path measures nothing physical,
    // so it is a failed run, not a T. Both kernels count clamps the same way before this.
    if (res.status != Status::failed && steps > 0 && res.pressure_clamps >= steps) {
        res.status = Status::failed;
        res.reason = "the area clamp acted on every one of the " + std::to_string(steps) +
                     " steps (collapsed or inverted ring)";
    }
    res.steps = steps;
    res.sim_time = static_cast<double>(steps) * p.dt;
    res.path_length = path;
    res.tortuosity = res.status == Status::failed ? NAN : path / H;
    res.area_min = std::isfinite(area_min) ? area_min : 0.0;
    res.area_max = std::isfinite(area_max) ? area_max : 0.0;
    res.touched_grains.clear();
    for (std::size_t g = 0; g < grains; ++g)
        if (touched[g]) res.touched_grains.push_back(static_cast<int>(g));
}

}  // namespace droptort
