#include "core/collisions.hpp"

#include <cmath>

namespace droptort {
namespace {

// Resolves point (x, y) against the candidates [first, last); xw is x in the [0, W) frame.
inline void resolve_point(const GridEntry* first, const GridEntry* last, double k_pen, double& x,
                          double& y, double& xw, double& vx, double& vy, double& px, double& py,
                          std::uint8_t* touched) {
    for (const GridEntry* e = first; e != last; ++e) {
        const double dx = xw - e->x, dy = y - e->y;
        const double d2 = dx * dx + dy * dy;
        if (!(d2 < e->r2)) continue;
        const double dist = std::sqrt(d2);
        double nx = 0.0, ny = 1.0;  // a point exactly at the centre leaves upwards
        if (dist > 0.0) {
            nx = dx / dist;
            ny = dy / dist;
        }
        const double depth = e->r - dist;
        px += k_pen * depth * nx;
        py += k_pen * depth * ny;
        x += depth * nx;
        xw += depth * nx;
        y += depth * ny;
        const double vn = vx * nx + vy * ny;
        if (vn < 0.0) {
            vx -= 2.0 * vn * nx;
            vy -= 2.0 * vn * ny;
        }
        touched[e->grain] = 1;
    }
}

}  // namespace

void resolve_collisions(const SimParams& p, const GrainGrid& grid, Broadphase mode, Droplet& d,
                        std::uint8_t* touched) {
    const int n = d.n();
    const double W = grid.width, inv_w = 1.0 / W;
    for (int i = 0; i < n; ++i) {
        double x = d.x[i], y = d.y[i], vx = d.vx[i], vy = d.vy[i];
        double px = 0.0, py = 0.0;
        double xw = grid.periodic ? x - W * std::floor(x * inv_w) : x;
        const GridEntry* end = nullptr;
        const GridEntry* first = nullptr;
        if (mode == Broadphase::grid) {
            first = grid.begin(xw, y, end);
        } else if (!grid.all.empty()) {
            first = grid.all.data();
            end = first + grid.all.size();
        }
        if (first != end) resolve_point(first, end, p.k_pen, x, y, xw, vx, vy, px, py, touched);
        if (!grid.periodic) {
            if (x < 0.0) {
                px += p.k_pen * -x;
                x = 0.0;
                if (vx < 0.0) vx = -vx;
            } else if (x > W) {
                px -= p.k_pen * (x - W);
                x = W;
                if (vx > 0.0) vx = -vx;
            }
        }
        d.x[i] = x;
        d.y[i] = y;
        d.vx[i] = vx;
        d.vy[i] = vy;
        d.px[i] = px;
        d.py[i] = py;
    }
}

}  // namespace droptort
