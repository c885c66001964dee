#include "core/constraints.hpp"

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
    for (int pass = 0; pass < p.constraint_passes; ++pass) {
        for (int i = 0; i < n; ++i) {
            const int j = i + 1 == n ? 0 : i + 1;
            const double rx = x[j] - x[i], ry = y[j] - y[i];
            const double len2 = rx * rx + ry * ry;
            const double lmax = limit * d0[i];
            if (!(len2 > lmax * lmax)) continue;
            const double len = std::sqrt(len2);
            const double s = 0.5 * (len - lmax) / len;  // each end moves half the excess
            const double cx = s * rx, cy = s * ry;
            x[i] += cx;
            y[i] += cy;
            x[j] -= cx;
            y[j] -= cy;
            vx[i] += cx * inv_dt;
            vy[i] += cy * inv_dt;
            vx[j] -= cx * inv_dt;
            vy[j] -= cy * inv_dt;
        }
    }
}

}  // namespace droptort
