#include "core/constraints.hpp"

#include <algorithm>
#include <cmath>

namespace droptort {
void apply_stretch_constraints(const SimParams& p, Droplet& d) {
    const int n = d.n();
    double* x = d.x.data();
    double* y = d.y.data();
    double* vx = d.vx.data();
    double* vy = d.vy.data();
    const double inv_dt = 1.0 / p.dt;
    const double* half_lmax = d.half_lmax.data();
    const double* lmax2 = d.lmax2.data();
    // The passes are a serial chain (spring i moves the point spring i+1 starts from), so
    // the cost is its latency: the shared point is carried in registers instead of going
    // through memory, and a spring within the limit skips the root and the division (a
    // predicted branch lets the next spring start without waiting for them; measured
    // faster than a branch-free max).
    for (int pass = 0; pass < p.constraint_passes; ++pass) {
        double ax = x[0], ay = y[0];
        for (int i = 0; i < n; ++i) {
            const int j = i + 1 == n ? 0 : i + 1;
            double bx = j == 0 ? x[0] : x[j];
            double by = j == 0 ? y[0] : y[j];
            const double rx = bx - ax, ry = by - ay;
            const double len2 = rx * rx + ry * ry;
            if (len2 > lmax2[i]) {
                // Each end moves half the excess: s = (len - lmax) / (2 len).
                const double s = 0.5 - half_lmax[i] / std::sqrt(len2);
                const double cx = s * rx, cy = s * ry;
                ax += cx;
                ay += cy;
                bx -= cx;
                by -= cy;
                vx[i] += cx * inv_dt;
                vy[i] += cy * inv_dt;
                vx[j] -= cx * inv_dt;
                vy[j] -= cy * inv_dt;
            }
            x[i] = ax;
            y[i] = ay;
            ax = bx;
            ay = by;
        }
        x[0] = ax;  // the last spring moved point 0 again
        y[0] = ay;
    }
}

}  // namespace droptort
