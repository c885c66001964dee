#pragma once
/// \file
/// What one droplet's traversal measured (docs/model.md\#measurements).
#include <string>
#include <vector>

namespace droptort {

/// How a droplet's run ended (docs/model.md\#stuck-and-failed).
enum class Status { exited, stuck, failed };
const char* to_string(Status s);

/// A point of a recorded centre-of-mass path.
struct PathPoint {
    double t, x, y;  ///< centre of mass at time t (x unwrapped)
};

/// A recorded sample of the enclosed area.
struct AreaSample {
    double t, y_com, area;
    double tension;  ///< mean spring tension (mean_spring_tension)
};

/// What one droplet's run measured.
struct DropletResult {
    Status status = Status::failed;
    std::string reason;        ///< why stuck or failed; empty when exited
    double x0 = 0.0;           ///< start x of the centre
    double tortuosity = 0.0;   ///< T = path length inside 0 <= y_com <= H, over H (Eq. 1)
    double path_length = 0.0;
    long steps = 0;
    double sim_time = 0.0;
    std::vector<int> touched_grains;  ///< ascending grain indices
    long pressure_clamps = 0;         ///< steps whose pressure used the area clamp
    double area_min = 0.0, area_max = 0.0;  ///< enclosed area while the centre is inside the medium
    double reference_area = 0.0;            ///< S0 (free-fall equilibrium), 0 if not measured
    std::vector<PathPoint> path;            ///< only with SimOptions::record_path or path_every
    std::vector<AreaSample> area;           ///< only with SimOptions::record_area_every > 0
    std::vector<double> ring_x, ring_y;     ///< final ring, only with record_path
};

}  // namespace droptort
