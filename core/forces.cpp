#include "core/forces.hpp"

#include <cmath>
#include <numbers>

namespace droptort {

double ring_area(const Droplet& d) {
    const int n = d.n();
    const double* x = d.x.data();
    const double* y = d.y.data();
    double v = 0.0;
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        // x_mid * (n_x l): for a CCW ring the outward normal times length is (dy, -dx).
        v += 0.5 * (x[i] + x[j]) * (y[j] - y[i]);
    }
    return v;
}

ForceReport compute_forces(const SimParams& p, Droplet& d) {
    const int n = d.n();
    const double* x = d.x.data();
    const double* y = d.y.data();
    const double* vx = d.vx.data();
    const double* vy = d.vy.data();
    const double* d0 = d.d0.data();
    double* fx = d.fx.data();
    double* fy = d.fy.data();
    const double gx = p.point_mass * p.gravity_x, gy = p.point_mass * p.gravity_y;
    for (int i = 0; i < n; ++i) {
        fx[i] = gx + d.px[i];
        fy[i] = gy + d.py[i];
    }
    // Springs (Eq. 2): F = (-ks (|r| - d0) - kd (v_i - v_j)·r/|r|) r/|r|, r = x_i - x_j.
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double rx = x[i] - x[j], ry = y[i] - y[j];
        const double len = std::sqrt(rx * rx + ry * ry);
        if (!(len > 0.0)) continue;  // coincident points: no direction, no force
        const double ux = rx / len, uy = ry / len;
        const double vrel = (vx[i] - vx[j]) * ux + (vy[i] - vy[j]) * uy;
        const double f = -p.ks * (len - d0[i]) - p.kd * vrel;
        fx[i] += f * ux;
        fy[i] += f * uy;
        fx[j] -= f * ux;
        fy[j] -= f * uy;
    }
    // Pressure (Eqs. 3-5): p = nRT / V, segment force p l n̂ = p (dy, -dx), half per endpoint.
    ForceReport rep;
    rep.area = ring_area(d);
    const double floor_area = p.area_clamp * std::numbers::pi * p.R0 * p.R0;
    // A self-intersecting ring has a small or negative area; the clamp keeps the pressure
    // finite and outward. A NaN area stays NaN and the simulation reports a failure.
    rep.clamped = rep.area < floor_area;
    const double v = rep.clamped ? floor_area : rep.area;
    const double half_p = 0.5 * p.nRT / v;
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double sx = half_p * (y[j] - y[i]);
        const double sy = -half_p * (x[j] - x[i]);
        fx[i] += sx;
        fy[i] += sy;
        fx[j] += sx;
        fy[j] += sy;
    }
    return rep;
}

double mean_spring_tension(const SimParams& p, const Droplet& d) {
    const int n = d.n();
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double rx = d.x[i] - d.x[j], ry = d.y[i] - d.y[j];
        const double len = std::sqrt(rx * rx + ry * ry);
        if (!(len > 0.0)) continue;
        const double vrel = ((d.vx[i] - d.vx[j]) * rx + (d.vy[i] - d.vy[j]) * ry) / len;
        sum += std::abs(p.ks * (len - d.d0[i]) + p.kd * vrel);
    }
    return sum / n;
}

}  // namespace droptort
