#include "core/droplet_batch.hpp"

#include <array>
#include <cmath>
#include <new>

namespace droptort {
namespace {

constexpr std::align_val_t kAlign{64};
constexpr int kPointArrays = 11;  // x y vx vy fx fy px py d0 half_lmax lmax2
// sx sy ref_y ref_t area_min area_max path steps since_sample clamps seen_x0 seen_x1 seen_y0
// seen_y1 live stop
constexpr int kLaneArrays = 16;
// A saved lane (DropletBatch::save_lane): the point arrays, then the measurements sx ...
// clamps (the seen box, live and stop are not state of the droplet).
constexpr int kSavedLaneScalars = 10;

// Every array a saved lane holds, in its order: the point arrays, then the measurements.
std::array<double*, kPointArrays + kSavedLaneScalars> saved_arrays(const BatchLanes& v) {
    return {v.x,  v.y,  v.vx,    v.vy,    v.fx,       v.fy,       v.px,   v.py,    v.d0,           v.half_lmax, v.lmax2,
            v.sx, v.sy, v.ref_y, v.ref_t, v.area_min, v.area_max, v.path, v.steps, v.since_sample, v.clamps};
}

}  // namespace

void DropletBatch::Free::operator()(double* p) const { ::operator delete[](p, kAlign); }

DropletBatch::DropletBatch(int np, int lanes) : np_(np), lanes_(lanes) {
    const std::size_t L = static_cast<std::size_t>(lanes), P = static_cast<std::size_t>(np) * L;
    // Every array starts on a 64-byte boundary: lanes is a multiple of 8 doubles.
    const std::size_t doubles =
        kPointArrays * P + (kLaneArrays + kBatchScratchDoubles) * L +
        (kBatchScratchInts * L * sizeof(int) + sizeof(double) - 1) / sizeof(double);
    mem_.reset(static_cast<double*>(::operator new[](doubles * sizeof(double), kAlign)));
    double* q = mem_.get();
    for (std::size_t k = 0; k < doubles; ++k) q[k] = 0.0;
    auto take = [&q](std::size_t n) {
        double* r = q;
        q += n;
        return r;
    };
    v_.lanes = lanes;
    for (double** a : {&v_.x, &v_.y, &v_.vx, &v_.vy, &v_.fx, &v_.fy, &v_.px, &v_.py, &v_.d0,
                       &v_.half_lmax, &v_.lmax2})
        *a = take(P);
    for (double** a : {&v_.sx, &v_.sy, &v_.ref_y, &v_.ref_t, &v_.area_min, &v_.area_max, &v_.path,
                       &v_.steps, &v_.since_sample, &v_.clamps, &v_.seen_x0, &v_.seen_x1, &v_.seen_y0,
                       &v_.seen_y1, &v_.live, &v_.stop})
        *a = take(L);
    v_.scratch = take(kBatchScratchDoubles * L);
    v_.iscratch = reinterpret_cast<int*>(q);
    v_.touched = nullptr;
    v_.touched_row = nullptr;
    for (int lane = 0; lane < lanes; ++lane) reset_seen(lane);
}

void DropletBatch::reset_seen(int lane) {
    v_.seen_x0[lane] = INFINITY;
    v_.seen_x1[lane] = -INFINITY;
    v_.seen_y0[lane] = INFINITY;
    v_.seen_y1[lane] = -INFINITY;
}

std::size_t DropletBatch::saved_lane_size(int np) {
    return static_cast<std::size_t>(kPointArrays) * static_cast<std::size_t>(np) + kSavedLaneScalars;
}

void DropletBatch::save_lane(int lane, double* out) const {
    const std::size_t L = static_cast<std::size_t>(lanes_), n = static_cast<std::size_t>(np_);
    const auto arrays = saved_arrays(v_);
    for (int a = 0; a < kPointArrays; ++a)
        for (std::size_t i = 0; i < n; ++i) *out++ = arrays[a][i * L + static_cast<std::size_t>(lane)];
    for (int a = kPointArrays; a < kPointArrays + kSavedLaneScalars; ++a) *out++ = arrays[a][lane];
}

void DropletBatch::restore_lane(int lane, const double* in) {
    const std::size_t L = static_cast<std::size_t>(lanes_), n = static_cast<std::size_t>(np_);
    const auto arrays = saved_arrays(v_);
    for (int a = 0; a < kPointArrays; ++a)
        for (std::size_t i = 0; i < n; ++i) arrays[a][i * L + static_cast<std::size_t>(lane)] = *in++;
    for (int a = kPointArrays; a < kPointArrays + kSavedLaneScalars; ++a) arrays[a][lane] = *in++;
    reset_seen(lane);
    v_.live[lane] = 1.0;
    v_.stop[lane] = 0.0;
}

void DropletBatch::load(int lane, const Droplet& d, double cx, double cy) {
    const int L = lanes_;
    for (int i = 0; i < np_; ++i) {
        const std::size_t k = static_cast<std::size_t>(i) * L + lane;
        v_.x[k] = d.x[i];
        v_.y[k] = d.y[i];
        v_.vx[k] = d.vx[i];
        v_.vy[k] = d.vy[i];
        v_.fx[k] = d.fx[i];
        v_.fy[k] = d.fy[i];
        v_.px[k] = d.px[i];
        v_.py[k] = d.py[i];
        v_.d0[k] = d.d0[i];
        v_.half_lmax[k] = d.half_lmax[i];
        v_.lmax2[k] = d.lmax2[i];
    }
    // simulate_droplet's locals before its first step.
    v_.sx[lane] = cx;
    v_.sy[lane] = cy;
    v_.ref_y[lane] = cy;
    v_.ref_t[lane] = 0.0;
    v_.area_min[lane] = INFINITY;
    v_.area_max[lane] = -INFINITY;
    v_.path[lane] = 0.0;
    v_.steps[lane] = 0.0;
    v_.since_sample[lane] = 0.0;
    v_.clamps[lane] = 0.0;
    reset_seen(lane);
    v_.live[lane] = 1.0;
    v_.stop[lane] = 0.0;
}

void DropletBatch::copy_lane(int lane, const DropletBatch& from, int src) {
    const BatchLanes& f = from.v_;
    for (int i = 0; i < np_; ++i) {
        const std::size_t k = static_cast<std::size_t>(i) * lanes_ + lane;
        const std::size_t j = static_cast<std::size_t>(i) * from.lanes_ + src;
        v_.x[k] = f.x[j];
        v_.y[k] = f.y[j];
        v_.vx[k] = f.vx[j];
        v_.vy[k] = f.vy[j];
        v_.fx[k] = f.fx[j];
        v_.fy[k] = f.fy[j];
        v_.px[k] = f.px[j];
        v_.py[k] = f.py[j];
        v_.d0[k] = f.d0[j];
        v_.half_lmax[k] = f.half_lmax[j];
        v_.lmax2[k] = f.lmax2[j];
    }
    v_.sx[lane] = f.sx[src];
    v_.sy[lane] = f.sy[src];
    v_.ref_y[lane] = f.ref_y[src];
    v_.ref_t[lane] = f.ref_t[src];
    v_.area_min[lane] = f.area_min[src];
    v_.area_max[lane] = f.area_max[src];
    v_.path[lane] = f.path[src];
    v_.steps[lane] = f.steps[src];
    v_.since_sample[lane] = f.since_sample[src];
    v_.clamps[lane] = f.clamps[src];
    v_.seen_x0[lane] = f.seen_x0[src];
    v_.seen_x1[lane] = f.seen_x1[src];
    v_.seen_y0[lane] = f.seen_y0[src];
    v_.seen_y1[lane] = f.seen_y1[src];
    v_.live[lane] = f.live[src];
    v_.stop[lane] = f.stop[src];
}

}  // namespace droptort
