#include "core/simulation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/batch_simulation.hpp"
#include "core/droplet.hpp"
#include "core/forces.hpp"
#include "core/integrator.hpp"
#include "core/traversal.hpp"

namespace droptort {

const char* to_string(Status s) {
    switch (s) {
        case Status::exited: return "exited";
        case Status::stuck: return "stuck";
        case Status::failed: return "failed";
    }
    return "failed";
}

double start_height(const Medium& m, const SimParams& p) {
    return m.domain.height + m.max_radius() + 1.6 * p.R0;
}

EquilibriumRing equilibrium_ring(const SimParams& p) {
    SimParams q = p;
    q.gravity_x = q.gravity_y = 0.0;
    Droplet d = make_droplet(q, 0.0, 0.0);
    compute_forces(q, d);
    const long total = std::lround(0.05 / q.dt), tail = std::max(1L, std::lround(0.01 / q.dt));
    double area = 0.0, tension = 0.0;
    for (long s = 0; s < total; ++s) {
        const ForceReport rep = verlet_step(q, nullptr, Broadphase::grid, d, nullptr);
        if (s >= total - tail) {
            area += rep.area;
            tension += mean_spring_tension(q, d);
        }
    }
    return {area / static_cast<double>(tail), tension / static_cast<double>(tail)};
}

DropletResult simulate_droplet(const Medium& m, const GrainGrid& grid, const SimParams& p, double x0,
                               const SimOptions& opt) {
    DropletResult res;
    res.x0 = x0;
    res.reference_area = opt.reference_area;
    const double H = m.domain.height;
    const double y0 = opt.start_y != 0.0 ? opt.start_y : start_height(m, p);
    Droplet d = make_droplet(p, x0, y0);
    std::vector<std::uint8_t> touched(m.grains.size() + 1, 0);
    compute_forces(p, d);

    const double blowup = p.blowup_area * std::numbers::pi * p.R0 * p.R0;
    const long max_steps = std::lround(p.max_time / p.dt);
    double cx, cy;
    centre_of_mass(d, cx, cy);
    double sx = cx, sy = cy;  // last path sample
    double ref_y = cy, ref_t = 0.0;
    double area_min = INFINITY, area_max = -INFINITY;
    const int every = opt.record_path ? 0 : opt.path_every;  // the compact path
    if (opt.record_path || every > 0) res.path.push_back({0.0, cx, cy});
    double path = 0.0;
    long s = 0;
    Stop stop = Stop::running;
    for (;;) {
        const ForceReport rep = verlet_step(p, &grid, opt.broadphase, d, touched.data());
        ++s;
        const double t = static_cast<double>(s) * p.dt;
        res.pressure_clamps += rep.clamped ? 1 : 0;
        centre_of_mass(d, cx, cy);
        if (!std::isfinite(rep.area) || !std::isfinite(cx) || !std::isfinite(cy)) {
            stop = Stop::non_finite;
            break;
        }
        if (rep.area > blowup) {
            stop = Stop::blow_up;
            break;
        }
        if (cy >= 0.0 && cy <= H) {
            area_min = std::min(area_min, rep.area);
            area_max = std::max(area_max, rep.area);
        }
        if (opt.record_area_every > 0 && s % opt.record_area_every == 0)
            res.area.push_back({t, cy, rep.area, mean_spring_tension(p, d)});
        const bool exited = cy < 0.0;
        if (exited || s % p.path_sample_interval == 0) {
            path += clipped_length(sx, sy, cx, cy, H);
            sx = cx;
            sy = cy;
            if (opt.record_path) res.path.push_back({t, cx, cy});
        }
        if (every > 0 && s % every == 0) res.path.push_back({t, sx, sy});
        if (exited) {
            stop = Stop::exited;
            // The droplet relaxing below the medium, for the area recording only.
            const long tail = opt.record_area_every > 0 ? std::lround(opt.record_after_exit / p.dt) : 0;
            std::vector<std::uint8_t> after(tail > 0 ? touched.size() : 0);  // not the traversal's contacts
            for (long k = 1; k <= tail; ++k) {
                const ForceReport r2 = verlet_step(p, &grid, opt.broadphase, d, after.data());
                if ((s + k) % opt.record_area_every == 0) {
                    double tx, ty;
                    centre_of_mass(d, tx, ty);
                    res.area.push_back({static_cast<double>(s + k) * p.dt, ty, r2.area, mean_spring_tension(p, d)});
                }
            }
            break;
        }
        if (cy < ref_y - p.stuck_drop) {
            ref_y = cy;
            ref_t = t;
        } else if (t - ref_t > p.stuck_window) {
            stop = Stop::no_progress;
            break;
        }
        if (s >= max_steps) {
            stop = Stop::time_cap;
            break;
        }
    }
    finish_result(res, stop, s, path, area_min, area_max, touched.data(), m.grains.size(), p, H);
    if (every > 0) end_compact_path(res.path, s, p.dt, sx, sy);
    if (opt.record_path) {
        res.ring_x = d.x;
        res.ring_y = d.y;
    }
    return res;
}

namespace {

// The scalar kernel for every start in parallel: the path for recordings.
std::vector<DropletResult> simulate_each(const Medium& m, const GrainGrid& grid, const SimParams& p,
                                         std::span<const double> x0s, const SimOptions& o) {
    std::vector<DropletResult> out(x0s.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, x0s.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                              out[i] = simulate_droplet(m, grid, p, x0s[i], o);
                      });
    return out;
}

}  // namespace

std::vector<DropletResult> simulate_droplets(const Medium& m, const SimParams& p,
                                             std::span<const double> x0s, const SimOptions& opt) {
    p.validate();
    validate_batch_options(opt);
    const GrainGrid grid = build_grain_grid(m);
    SimOptions o = opt;
    if (o.measure_area_ratio && o.reference_area == 0.0) o.reference_area = equilibrium_area(p);
    // Recordings grow per step; they stay on the scalar reference path. So do calls with so
    // few starts that a block of 8 lanes would be mostly idle: one 8-lane step costs about as
    // much as 2.5 scalar droplet steps (measured: 1 droplet, 240 vs 95 ns per point-step).
    if (o.record_path || o.record_area_every > 0) return simulate_each(m, grid, p, x0s, o);
    if (o.lanes == 0 && x0s.size() < kBatchMinStarts) return simulate_each(m, grid, p, x0s, o);
    return simulate_droplets_batch(m, grid, p, x0s, o);
}

}  // namespace droptort
