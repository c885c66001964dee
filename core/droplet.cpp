#include "core/droplet.hpp"

#include <cmath>
#include <numbers>

namespace droptort {

Droplet make_droplet(const SimParams& p, double cx, double cy) {
    Droplet d;
    const auto n = static_cast<std::size_t>(p.np);
    for (auto* v : {&d.x, &d.y, &d.vx, &d.vy, &d.fx, &d.fy, &d.px, &d.py, &d.d0, &d.half_lmax, &d.lmax2}) v->assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
        d.x[i] = cx + p.R0 * std::cos(a);
        d.y[i] = cy + p.R0 * std::sin(a);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        d.d0[i] = std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]);
        d.half_lmax[i] = 0.5 * (1.0 + p.max_stretch) * d.d0[i];
        d.lmax2[i] = 4.0 * d.half_lmax[i] * d.half_lmax[i];
    }
    return d;
}

}  // namespace droptort
