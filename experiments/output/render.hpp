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
    std::string subtitle;     // lines under the title ('\n' between them) when not empty
    // Drawn thin and grey under the droplets' paths (e.g. earlier accepted layouts' paths).
    std::vector<std::vector<PathPoint>> thin_paths;
    // >= 0: drops[thick] is drawn thick and on top, every other droplet thin, and only the
    // grains it touched are shaded. -1: one droplet is thick, several are all thin.
    int thick = -1;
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
