#include "core/batch_simulation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/droplet_batch.hpp"
#include "core/forces.hpp"
#include "core/input_error.hpp"
#include "core/traversal.hpp"

namespace droptort {
namespace {

// Blocks of about this many starts per lane: each block refills its lanes with its next start,
// so lanes stay busy until a block's last droplets. The block count depends only on the number
// of starts and the lane width, never on the threads; block b takes the starts b, b + blocks,
// b + 2 blocks, ..., so that neighbouring starts, which tend to behave alike (stuck or not),
// spread over the blocks and the blocks finish at about the same time.
constexpr std::size_t kStartsPerLane = 4;

// The grid's candidate lists as structure of arrays, for the kernel's per-lane loads.
struct EntryArrays {
    std::vector<double> x, y, r, r2;
    std::vector<int> grain;
    explicit EntryArrays(const std::vector<GridEntry>& e) {
        for (const GridEntry& g : e) {
            x.push_back(g.x);
            y.push_back(g.y);
            r.push_back(g.r);
            r2.push_back(g.r2);
            grain.push_back(g.grain);
        }
    }
};

// The kernel's contact prefilter (BatchConstants::fnx ...): a grid kPrefilterSplit times finer
// than the GrainGrid in each direction over the same box. A fine cell lists every grain image
// whose disc, widened by 'margin', reaches the cell; the margin (1e-9 of the box) is far above
// the rounding of the point's cell coordinate and of the containment test (about 1e-16).
// Split 2 runs as fast as 4 (A/B, 200 droplets: 16.4 vs 16.6 ns/point-step at 284 grains)
// and costs a quarter of the memory and set-up per call (284 grains: 0.5 ms instead of 2.9).
constexpr int kPrefilterSplit = 2;

struct ContactPrefilter {
    int nx = 0, ny = 0;
    double inv_w = 0.0, inv_h = 0.0;
    std::vector<std::int64_t> list;  // first | count << 32
    std::vector<double> x, y, r2;

    explicit ContactPrefilter(const GrainGrid& g) {
        if (g.nx == 0) return;
        nx = g.nx * kPrefilterSplit;
        ny = g.ny * kPrefilterSplit;
        const double cw = g.width / nx, ch = (g.y_hi - g.y_lo) / ny;
        inv_w = 1.0 / cw;
        inv_h = 1.0 / ch;
        const double margin = 1e-9 * (g.width + (g.y_hi - g.y_lo));
        // Two passes over the same cells: count per cell, then fill.
        std::vector<int> count(static_cast<std::size_t>(nx) * ny, 0), fill;
        auto for_each_cell = [&](auto&& visit) {
            for (std::size_t k = 0; k < g.all.size(); ++k) {
                const GridEntry& e = g.all[k];
                const double r = e.r + margin;
                const int x0 = std::max(0, static_cast<int>(std::floor((e.x - r) / cw)) - 1);
                const int x1 = std::min(nx - 1, static_cast<int>(std::floor((e.x + r) / cw)) + 1);
                const int y0 =
                    std::max(0, static_cast<int>(std::floor((e.y - r - g.y_lo) / ch)) - 1);
                const int y1 =
                    std::min(ny - 1, static_cast<int>(std::floor((e.y + r - g.y_lo) / ch)) + 1);
                for (int cy = y0; cy <= y1; ++cy) {
                    for (int cx = x0; cx <= x1; ++cx) {
                        const double lx = cx * cw, ly = g.y_lo + cy * ch;
                        const double qx = std::clamp(e.x, lx, lx + cw) - e.x;
                        const double qy = std::clamp(e.y, ly, ly + ch) - e.y;
                        if (qx * qx + qy * qy <= r * r)
                            visit(static_cast<std::size_t>(cy) * nx + cx, e);
                    }
                }
            }
        };
        for_each_cell([&](std::size_t cell, const GridEntry&) { ++count[cell]; });
        list.resize(count.size());
        fill.resize(count.size());
        std::int64_t first = 0;
        for (std::size_t cell = 0; cell < count.size(); ++cell) {
            list[cell] = first | static_cast<std::int64_t>(count[cell]) << 32;
            fill[cell] = static_cast<int>(first);
            first += count[cell];
        }
        x.resize(static_cast<std::size_t>(first));
        y.resize(x.size());
        r2.resize(x.size());
        for_each_cell([&](std::size_t cell, const GridEntry& e) {
            const auto k = static_cast<std::size_t>(fill[cell]++);
            x[k] = e.x;
            y[k] = e.y;
            r2[k] = e.r2;
        });
    }
};

// The narrowest of 8, 16, 32 that holds n droplets, at most 'widest'.
int lanes_for(std::size_t n, int widest) {
    for (int w : {8, 16, 32})
        if (w >= widest || n <= static_cast<std::size_t>(w)) return std::min(w, widest);
    return widest;
}

struct Context {
    Context(const SimParams& params, const SimOptions& options) : p(params), opt(options) {}
    const SimParams& p;
    const SimOptions& opt;
    double H = 1.0, y0 = 0.0;
    std::size_t grains = 0;
    BatchConstants c;
    BatchKernel kernel8 = nullptr, kernel16 = nullptr, kernel32 = nullptr;
    BatchKernel kernel(int lanes) const {
        return lanes == 8 ? kernel8 : lanes == 16 ? kernel16 : kernel32;
    }
};

// One block: the starts x0s[which[0]], x0s[which[1]], ..., results to out[which[k]]. Lanes
// take the block's starts in order as earlier droplets stop; when none are left and at most
// half the lanes are live, the live ones move to a narrower block. A droplet's bits do not
// depend on its lane or its neighbours.
void run_block(const Context& ctx, std::span<const double> x0s, std::span<const std::size_t> which,
               DropletResult* out, int widest) {
    const SimParams& p = ctx.p;
    const std::size_t n = which.size(), stride = ctx.grains + 1;
    int L = lanes_for(n, widest);
    DropletBatch batch(p.np, L);
    // touched rows: one per lane of the first (widest) block, plus one for idle lanes
    const int idle_row = L;
    std::vector<std::uint8_t> touched((static_cast<std::size_t>(L) + 1) * stride, 0);
    std::vector<int> row(static_cast<std::size_t>(L)), row_offset(static_cast<std::size_t>(L));
    std::vector<std::size_t> start(static_cast<std::size_t>(L), 0);
    std::vector<int> stopped;
    // The compact path of each lane's droplet (SimOptions::path_every), as simulate_droplet's.
    const int every = ctx.opt.record_path ? 0 : ctx.opt.path_every;
    std::vector<std::vector<PathPoint>> lane_path(every > 0 ? static_cast<std::size_t>(L) : 0);
    std::size_t next = 0;
    int live = 0;

    auto load = [&](int lane, int r) {
        const std::size_t k = next++;
        Droplet d = make_droplet(p, x0s[which[k]], ctx.y0);
        compute_forces(p, d);
        double cx, cy;
        centre_of_mass(d, cx, cy);
        batch.load(lane, d, cx, cy);
        if (every > 0) lane_path[lane] = {{0.0, cx, cy}};
        start[lane] = k;
        row[lane] = r;
        std::memset(touched.data() + static_cast<std::size_t>(r) * stride, 0, stride);
    };
    auto idle = [&](DropletBatch& b, int lane, int copy_of) {
        // An idle lane computes a copy of a live droplet (finite, ordinary numbers) and its
        // results are ignored; it writes its touched grains to the idle row.
        b.copy_lane(lane, b, copy_of);
        b.set_live(lane, false);
        row[lane] = idle_row;
    };
    for (int lane = 0; lane < L; ++lane) {
        if (next < n) {
            load(lane, lane);
            ++live;
        } else {
            idle(batch, lane, 0);
        }
    }
    while (live > 0) {
        BatchLanes& v = batch.lanes_view();
        for (int lane = 0; lane < L; ++lane)
            row_offset[lane] = row[lane] * static_cast<int>(stride);
        v.touched = touched.data();
        v.touched_row = row_offset.data();
        ctx.kernel(L)(ctx.c, v);
        int some_live = -1;
        stopped.clear();
        for (int lane = 0; lane < L; ++lane) {
            if (!batch.live(lane)) continue;
            const int code = batch.stop(lane);
            const long s = batch.steps(lane);
            // simulate_droplet's order: a failed step takes no sample, the others may.
            if (every > 0 && code != static_cast<int>(Stop::non_finite) &&
                code != static_cast<int>(Stop::blow_up) && s % every == 0)
                lane_path[lane].push_back({static_cast<double>(s) * p.dt, batch.sample_x(lane), batch.sample_y(lane)});
            if (code == 0) {
                some_live = lane;
                continue;
            }
            DropletResult& res = out[which[start[lane]]];
            res = DropletResult{};
            res.x0 = x0s[which[start[lane]]];
            res.reference_area = ctx.opt.reference_area;
            res.pressure_clamps = batch.clamps(lane);
            finish_result(res, static_cast<Stop>(batch.stop(lane)), batch.steps(lane),
                          batch.path(lane), batch.area_min(lane), batch.area_max(lane),
                          touched.data() + static_cast<std::size_t>(row[lane]) * stride, ctx.grains,
                          p, ctx.H);
            if (every > 0) {
                end_compact_path(lane_path[lane], s, p.dt, batch.sample_x(lane), batch.sample_y(lane));
                res.path = std::move(lane_path[lane]);
            }
            if (next < n) {
                load(lane, row[lane]);
                some_live = lane;
            } else {
                stopped.push_back(lane);
                --live;
            }
        }
        if (live == 0) break;
        for (int lane : stopped) idle(batch, lane, some_live);
        if (next == n && L > 8 && live <= L / 2) {
            // Compact the live droplets into the narrowest block that holds them.
            const int narrow = lanes_for(static_cast<std::size_t>(live), L);
            DropletBatch nb(p.np, narrow);
            std::vector<int> nrow(static_cast<std::size_t>(narrow), idle_row);
            std::vector<std::size_t> nstart(static_cast<std::size_t>(narrow), 0);
            std::vector<std::vector<PathPoint>> npath(every > 0 ? static_cast<std::size_t>(narrow) : 0);
            int k = 0;
            for (int lane = 0; lane < L; ++lane) {
                if (!batch.live(lane)) continue;
                nb.copy_lane(k, batch, lane);
                if (every > 0) npath[k] = std::move(lane_path[lane]);
                nrow[k] = row[lane];
                nstart[k] = start[lane];
                ++k;
            }
            for (int lane = k; lane < narrow; ++lane) {
                nb.copy_lane(lane, nb, 0);
                nb.set_live(lane, false);
            }
            batch = std::move(nb);
            row = std::move(nrow);
            start = std::move(nstart);
            lane_path = std::move(npath);
            row_offset.resize(static_cast<std::size_t>(narrow));
            L = narrow;
        }
    }
}

}  // namespace

void validate_batch_options(const SimOptions& opt) {
    if (opt.lanes != 0 && opt.lanes != 8 && opt.lanes != 16 && opt.lanes != 32)
        throw InputError("lanes", "must be 0 (automatic), 8, 16 or 32 (got " +
                                      std::to_string(opt.lanes) + ")");
    if (opt.path_every < 0)
        throw InputError("path_every", "must be >= 0 (0: no compact path; got " + std::to_string(opt.path_every) + ")");
    if (!simd_isa_supported(opt.simd))
        throw InputError("simd", std::string("this CPU does not support ") + to_string(opt.simd));
}

std::vector<DropletResult> simulate_droplets_batch(const Medium& m, const GrainGrid& grid,
                                                   const SimParams& p, std::span<const double> x0s,
                                                   const SimOptions& opt) {
    validate_batch_options(opt);
    const SimdIsa isa = opt.simd == SimdIsa::automatic ? best_simd_isa() : opt.simd;
    const int widest = opt.lanes != 0 ? opt.lanes : default_lanes(isa);

    Context ctx(p, opt);
    ctx.H = m.domain.height;
    ctx.y0 = opt.start_y != 0.0 ? opt.start_y : start_height(m, p);
    ctx.grains = m.grains.size();
    BatchKernel (*table)(int) = isa == SimdIsa::avx512 ? batch_kernel_avx512
                                : isa == SimdIsa::avx2 ? batch_kernel_avx2
                                                       : batch_kernel_sse2;
    ctx.kernel8 = table(8);
    ctx.kernel16 = table(16);
    ctx.kernel32 = table(32);

    // The parameters in the exact form the scalar kernel computes them.
    BatchConstants& c = ctx.c;
    c.np = p.np;
    c.passes = p.constraint_passes;
    c.np_d = static_cast<double>(p.np);
    c.dt = p.dt;
    c.h = 0.5 * p.dt / p.point_mass;
    c.inv_dt = 1.0 / p.dt;
    c.gx = p.point_mass * p.gravity_x;
    c.gy = p.point_mass * p.gravity_y;
    c.ks = p.ks;
    c.kd = p.kd;
    c.nRT = p.nRT;
    c.floor_area = p.area_clamp * std::numbers::pi * p.R0 * p.R0;
    c.k_pen = p.k_pen;
    c.H = m.domain.height;
    c.blowup = p.blowup_area * std::numbers::pi * p.R0 * p.R0;
    c.stuck_drop = p.stuck_drop;
    c.stuck_window = p.stuck_window;
    c.max_steps = static_cast<double>(std::lround(p.max_time / p.dt));
    c.sample_interval = static_cast<double>(p.path_sample_interval);
    c.single_step = !opt.record_path && opt.path_every > 0;
    c.use_grid = opt.broadphase == Broadphase::grid;
    c.periodic = grid.periodic;
    c.W = grid.width;
    c.inv_w = 1.0 / grid.width;
    c.y_lo = grid.y_lo;
    c.y_hi = grid.y_hi;
    c.inv_cell_w = grid.inv_cell_w;
    c.inv_cell_h = grid.inv_cell_h;
    c.nx = grid.nx;
    c.ny = grid.ny;
    c.cell_start = grid.cell_start.data();
    const EntryArrays entries(c.use_grid ? grid.entries : grid.all);
    c.n_entries = static_cast<int>(entries.x.size());
    c.ex = entries.x.data();
    c.ey = entries.y.data();
    c.er = entries.r.data();
    c.er2 = entries.r2.data();
    c.eg = entries.grain.data();
    const ContactPrefilter prefilter(grid);
    if (c.use_grid) {
        c.fnx = prefilter.nx;
        c.fny = prefilter.ny;
        c.f_inv_w = prefilter.inv_w;
        c.f_inv_h = prefilter.inv_h;
        c.f_list = prefilter.list.data();
        c.f_x = prefilter.x.data();
        c.f_y = prefilter.y.data();
        c.f_r2 = prefilter.r2.data();
    }

    std::vector<DropletResult> out(x0s.size());
    const std::size_t n = x0s.size();
    const std::size_t per_block = kStartsPerLane * static_cast<std::size_t>(widest);
    const std::size_t blocks = (n + per_block - 1) / per_block;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t b = r.begin(); b != r.end(); ++b) {
                              std::vector<std::size_t> which;
                              for (std::size_t k = b; k < n; k += blocks) which.push_back(k);
                              run_block(ctx, x0s, which, out.data(), widest);
                          }
                      });
    return out;
}

}  // namespace droptort
