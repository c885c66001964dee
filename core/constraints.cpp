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
    const double* d0 = d.d0.data();
    const double limit = 1.0 + p.max_stretch;
    const double inv_dt = 1.0 / p.dt;
    // The passes are a serial chain (spring i moves the point spring i+1 starts from), so
    // the cost is its latency: the shared point is carried in registers instead of going
    // through memory, and the over-limit test is branch-free (s = 0 leaves a spring as it
    // is, bit for bit) because whether a spring is over the limit is unpredictable.
    for (int pass = 0; pass < p.constraint_passes; ++pass) {
        double ax = x[0], ay = y[0];
        for (int i = 0; i < n; ++i) {
            const int j = i + 1 == n ? 0 : i + 1;
            const double bx = j == 0 ? x[0] : x[j], by = j == 0 ? y[0] : y[j];
            const double rx = bx - ax, ry = by - ay;
            const double len = std::sqrt(rx * rx + ry * ry);
            const double lmax = limit * d0[i];
            // Each end moves half the excess; s = 0 when the spring is within the limit.
            const double s = std::max(0.0, 0.5 * (len - lmax) / len);
            const double cx = s * rx, cy = s * ry;
            x[i] = ax + cx;
            y[i] = ay + cy;
            vx[i] += cx * inv_dt;
            vy[i] += cy * inv_dt;
            vx[j] -= cx * inv_dt;
            vy[j] -= cy * inv_dt;
            ax = bx - cx;
            ay = by - cy;
        }
        x[0] = ax;  // the last spring moved point 0 again
        y[0] = ay;
    }
}

}  // namespace droptort
