#include "core/sim_params.hpp"

#include <cmath>
#include "core/input_error.hpp"
#include "core/json_object.hpp"

namespace droptort {
namespace {

void require(bool ok, const char* field, const char* range, double value) {
    if (!ok) throw InputError(field, std::string("must be ") + range + " (got " + number_text(value) + ")");
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void SimParams::validate() const {
    require(np >= 3 && np <= 4096, "np", "an integer in [3, 4096]", np);
    require(positive(point_mass), "point_mass", "> 0", point_mass);
    require(positive(R0), "R0", "> 0", R0);
    require(non_negative(ks), "ks", ">= 0", ks);
    require(non_negative(kd), "kd", ">= 0", kd);
    require(std::isfinite(gravity_x), "gravity[0]", "finite", gravity_x);
    require(std::isfinite(gravity_y), "gravity[1]", "finite", gravity_y);
    require(positive(nRT), "nRT", "> 0", nRT);
    require(positive(dt) && dt <= 1e-2, "dt", "in (0, 0.01]", dt);
    require(positive(max_stretch) && max_stretch <= 10.0, "max_stretch", "in (0, 10]", max_stretch);
    require(constraint_passes >= 0 && constraint_passes <= 100, "constraint_passes",
            "an integer in [0, 100]", constraint_passes);
    require(non_negative(k_pen), "k_pen", ">= 0", k_pen);
    require(positive(area_clamp) && area_clamp < 1.0, "area_clamp", "in (0, 1)", area_clamp);
    require(path_sample_interval >= 1 && path_sample_interval <= 1000000, "path_sample_interval",
            "an integer in [1, 1000000]", path_sample_interval);
    require(positive(max_time) && max_time <= 1e3, "max_time", "in (0, 1000]", max_time);
    // A run is at most kMaxSteps steps (a dt of 1e-300 would otherwise never end).
    if (!(max_time / dt <= kMaxSteps))
        throw InputError("dt", "must be >= max_time / " + number_text(kMaxSteps) + " (at most " +
                                   number_text(kMaxSteps) + " steps per droplet; got " + number_text(dt) + ")");
    require(positive(stuck_window), "stuck_window", "> 0", stuck_window);
    require(positive(stuck_drop), "stuck_drop", "> 0", stuck_drop);
    require(std::isfinite(blowup_area) && blowup_area > 1.0, "blowup_area", "> 1", blowup_area);
}

}  // namespace droptort
