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

// The kernel's contact prefilter (BatchConstants::g_x ..., rebuild_list() in
// core/batch_kernel.inl): the broadphase's grain images (GrainGrid::all, the same doubles)
// sorted by y, so that a lane's list is built from the images in its box's band. nb_eps =
// 1e-9 of the box sizes is far above the rounding of a point's frame coordinate (about 1e-12
// of them for coordinates within nb_bound = 1e3 box sizes) and far below anything a grain or
// a droplet does.
struct PrefilterGrains {
    std::vector<double> x, y, reach, r2;
    double reach_max = 0.0, eps = 0.0, bound = 0.0;

    PrefilterGrains(const Medium& m, const GrainGrid& grid) {
        const double size = m.domain.width + m.domain.height + 2.0 * m.max_radius();
        eps = 1e-9 * size;
        bound = 1e3 * size;
        std::vector<GridEntry> g = grid.all;
        std::stable_sort(g.begin(), g.end(), [](const GridEntry& a, const GridEntry& b) { return a.y < b.y; });
        for (const GridEntry& e : g) {
            x.push_back(e.x);
            y.push_back(e.y);
            reach.push_back(e.r + 2.0 * eps);
            r2.push_back(e.r2);
            reach_max = std::max(reach_max, e.r + 2.0 * eps);
        }
    }
};

// How far (in units of R0) a droplet's points may move before its lane's list is rebuilt.
constexpr double kNeighbourMargin = 0.4;

// Every lane's list empty and its box empty, so its first step rebuilds it.
void init_neighbour_lists(BatchLanes& v) {
    const int L = v.lanes;
    for (int k = 0; k < 4 * L; ++k) v.scratch[kScratchBox * L + k] = k / L % 2 == 0 ? INFINITY : -INFINITY;
    for (int k = 0; k < 3 * kNeighbourCap * L; ++k) {
        const bool r2_row = k >= 2 * kNeighbourCap * L;
        v.scratch[kScratchList * L + k] = r2_row ? -1.0 : 0.0;
    }
    for (int k = 0; k < 2 * L; ++k) v.iscratch[kScratchCount * L + k] = 0;
}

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
    init_neighbour_lists(batch.lanes_view());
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
            init_neighbour_lists(nb.lanes_view());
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
    const PrefilterGrains pg(m, grid);
    c.n_grains = static_cast<int>(pg.x.size());
    c.g_x = pg.x.data();
    c.g_y = pg.y.data();
    c.g_reach = pg.reach.data();
    c.g_r2 = pg.r2.data();
    c.g_reach_max = pg.reach_max;
    c.nb_eps = pg.eps;
    c.nb_bound = pg.bound;
    c.nb_margin = kNeighbourMargin * p.R0;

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
