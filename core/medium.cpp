#include "core/medium.hpp"

#include <limits>

#include <algorithm>
#include <cmath>

#include "core/input_error.hpp"
#include "core/json_object.hpp"

namespace droptort {

double Medium::max_radius() const {
    double r = 0.0;
    for (const Grain& g : grains) r = std::max(r, g.r);
    return r;
}

void Medium::validate() const {
    auto bad = [](const std::string& field, const std::string& range, double v) {
        throw InputError(field, "must be " + range + " (got " + number_text(v) + ")");
    };
    const double W = domain.width, H = domain.height;
    if (!(std::isfinite(W) && W > 0.0 && W <= 1e6)) bad("domain.width", "in (0, 1e6]", W);
    if (!(std::isfinite(H) && H > 0.0 && H <= 1e6)) bad("domain.height", "in (0, 1e6]", H);
    if (grains.size() > static_cast<std::size_t>(kMaxGrains))
        throw InputError("grains", "must hold at most " + std::to_string(kMaxGrains) + " grains (got " +
                                       std::to_string(grains.size()) + ")");
    for (std::size_t i = 0; i < grains.size(); ++i) {
        const Grain& g = grains[i];
        const std::string at = "grains[" + std::to_string(i) + "]";
        // A grain wider than half the period would overlap its own image.
        if (!(std::isfinite(g.r) && g.r > 0.0 && g.r < 0.5 * std::min(W, H)))
            bad(at + ".r", "in (0, min(width, height)/2)", g.r);
        if (!(std::isfinite(g.x) && g.x >= 0.0 && g.x <= W)) bad(at + ".x", "in [0, width]", g.x);
        if (!(std::isfinite(g.y) && g.y >= 0.0 && g.y <= H)) bad(at + ".y", "in [0, height]", g.y);
    }
}

double min_surface_gap(const Medium& m) {
    double best = std::numeric_limits<double>::infinity();
    const double W = m.domain.width;
    for (std::size_t i = 0; i < m.grains.size(); ++i)
        for (std::size_t j = i + 1; j < m.grains.size(); ++j) {
            const Grain &a = m.grains[i], &b = m.grains[j];
            double dx = std::abs(a.x - b.x);
            if (m.domain.periodic_x) dx = std::min(dx, std::abs(W - dx));
            best = std::min(best, std::hypot(dx, a.y - b.y) - a.r - b.r);
        }
    return best;
}

}  // namespace droptort
