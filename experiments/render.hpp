#pragma once
// Pictures of a medium and droplets (Cairo PNG): grains, centre-of-mass paths, final rings.
#include <string>
#include <vector>

#include "core/droplet_result.hpp"
#include "core/medium.hpp"

namespace droptort {

struct RenderOptions {
    int width_px = 700;       // pixels across the domain width
    std::string title;        // drawn top left when not empty
    // Drawn thin and grey under the droplets' paths (e.g. earlier accepted layouts' paths).
    std::vector<std::vector<PathPoint>> thin_paths;
};

// Writes a PNG to 'path' (directly; callers wanting atomicity pass a temporary path).
// Grains the droplets touched are shaded darker; paths are wrapped into the periodic frame.
void render_png(const std::string& path, const Medium& m, const std::vector<DropletResult>& drops,
                double start_y, const RenderOptions& opt = {});

// Fig. 3 of the paper: centre-of-mass positions of many droplets alpha-blended (where
// droplets linger it darkens), the paths of those that exited in grey, grains as wireframe.
void render_occupancy_png(const std::string& path, const Medium& m, const std::vector<DropletResult>& drops,
                          double start_y, const std::string& title);

}  // namespace droptort
