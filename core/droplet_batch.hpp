#pragma once
// A block of droplets side by side in SIMD lanes: the batch kernel's state (structure of
// arrays, core/batch_kernel.hpp) and what the driver does with a lane: load a fresh droplet,
// read a stopped one's measurements, copy a lane (to compact a block into fewer lanes).
// Sized once; with np = 20 and 32 lanes it holds about 63 KB, plus about 28 KB of
// per-lane neighbour lists in the kernel's scratch (core/batch_kernel.inl).
#include <cstddef>
#include <memory>

#include "core/batch_kernel.hpp"
#include "core/droplet.hpp"

namespace droptort {

class DropletBatch {
public:
    DropletBatch(int np, int lanes);  // lanes: 8, 16 or 32; every lane idle
    int lanes() const { return lanes_; }
    int np() const { return np_; }

    // Lane 'lane' takes droplet d at step 0: d after its first force evaluation, at rest,
    // with centre of mass (cx, cy), as simulate_droplet starts. The lane becomes live.
    void load(int lane, const Droplet& d, double cx, double cy);
    // Lane 'lane' becomes a copy of lane 'src' of 'from' (same np), state and measurements.
    void copy_lane(int lane, const DropletBatch& from, int src);
    void set_live(int lane, bool live) { v_.live[lane] = live ? 1.0 : 0.0; }
    // A lane's droplet as saved_lane_size(np) doubles: its points and measurements, all the
    // kernel carries from one step to the next but the neighbour list, which is rebuilt as
    // needed and never changes a bit. restore_lane makes the lane live with that droplet and
    // an empty seen box.
    static std::size_t saved_lane_size(int np);
    void save_lane(int lane, double* out) const;
    void restore_lane(int lane, const double* in);
    // The lane's seen box (BatchLanes::seen_x0 ...) emptied.
    void reset_seen(int lane);
    double seen_x0(int lane) const { return v_.seen_x0[lane]; }
    double seen_x1(int lane) const { return v_.seen_x1[lane]; }
    double seen_y0(int lane) const { return v_.seen_y0[lane]; }
    double seen_y1(int lane) const { return v_.seen_y1[lane]; }

    bool live(int lane) const { return v_.live[lane] != 0.0; }
    int stop(int lane) const { return static_cast<int>(v_.stop[lane]); }
    long steps(int lane) const { return static_cast<long>(v_.steps[lane]); }
    long clamps(int lane) const { return static_cast<long>(v_.clamps[lane]); }
    double path(int lane) const { return v_.path[lane]; }
    double sample_x(int lane) const { return v_.sx[lane]; }  // the last path sample
    double sample_y(int lane) const { return v_.sy[lane]; }
    double area_min(int lane) const { return v_.area_min[lane]; }
    double area_max(int lane) const { return v_.area_max[lane]; }

    // The kernel's view; the caller sets touched and touched_row.
    BatchLanes& lanes_view() { return v_; }

private:
    struct Free {
        void operator()(double* p) const;
    };
    int np_, lanes_;
    std::unique_ptr<double[], Free> mem_;
    BatchLanes v_{};
};

}  // namespace droptort
