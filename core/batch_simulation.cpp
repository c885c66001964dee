#include "core/batch_simulation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <numbers>

#include "core/droplet_batch.hpp"
#include "core/droplet_recording.hpp"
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

// The kernel's contact prefilter (BatchMedium::g_x ..., rebuild_list() in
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

// How far a droplet's points may move before its lane's list is rebuilt: R0, but at most 0.9
// of the largest grain radius, beyond which a list of small grains grows faster than the
// rebuilds it saves. Any margin gives the same bits. Against the earlier 0.4 R0 (AVX-512, 32
// lanes, droptort_bench's BM_batch, 3 alternating rounds): 0.95 of the time per point-step at
// 45 grains (r = 0.05: the margin is R0) on 1 and 2 threads, 1.00 at 284 (r = 0.02: 0.6 R0);
// 1.3 R0 was no faster at 45 and 1.03 at 284.
double neighbour_margin(const Medium& m, const SimParams& p) {
    const double r = m.max_radius();
    return r > 0.0 ? std::min(p.R0, 0.9 * r) : p.R0;
}

// Lane 'lane's neighbour list emptied (its box holds no point), so that its next collisions
// resolve every point exactly and rebuild the list: a new block's lanes, and a lane that takes a
// droplet of another medium, whose grains the old list does not hold.
void empty_neighbour_list(BatchLanes& v, int lane) {
    const int L = v.lanes;
    for (int row = 0; row < 4; ++row) v.scratch[(kScratchBox + row) * L + lane] = row % 2 == 0 ? INFINITY : -INFINITY;
}

// Every lane's list empty and its box empty, so its first step rebuilds it.
void init_neighbour_lists(BatchLanes& v) {
    const int L = v.lanes;
    for (int lane = 0; lane < L; ++lane) empty_neighbour_list(v, lane);
    for (int k = 0; k < 3 * kNeighbourCap * L; ++k) {
        const bool r2_row = k >= 2 * kNeighbourCap * L;
        v.scratch[kScratchList * L + k] = r2_row ? -1.0 : 0.0;
    }
    for (int k = 0; k < kBatchScratchInts * L; ++k) v.iscratch[k] = 0;
}

// The narrowest of 8, 16, 32 that holds n droplets, at most 'widest'.
int lanes_for(std::size_t n, int widest) {
    for (int w : {8, 16, 32})
        if (w >= widest || n <= static_cast<std::size_t>(w)) return std::min(w, widest);
    return widest;
}

SimdIsa resolved_isa(const SimOptions& opt) { return opt.simd == SimdIsa::automatic ? best_simd_isa() : opt.simd; }

// Everything the blocks of one medium share: the parameters in the exact form the scalar
// kernel computes them, the broadphase arrays they point into, and the kernels. Built once per
// medium; its arrays must not move, so it is neither copied nor moved.
struct MediumRun {
    MediumRun(const Medium& m, const GrainGrid& g, const SimParams& params, const SimOptions& options)
        : p(params), opt(options), grid(g), entries(opt.broadphase == Broadphase::grid ? g.entries : g.all), pg(m, g) {
        const SimdIsa isa = resolved_isa(opt);
        widest = opt.lanes != 0 ? opt.lanes : default_lanes(isa);
        H = m.domain.height;
        y0 = opt.start_y != 0.0 ? opt.start_y : start_height(m, p);
        grains = m.grains.size();
        BatchKernel (*table)(int) = isa == SimdIsa::avx512 ? batch_kernel_avx512
                                    : isa == SimdIsa::avx2 ? batch_kernel_avx2
                                                           : batch_kernel_sse2;
        kernel8 = table(8);
        kernel16 = table(16);
        kernel32 = table(32);
        max_steps = std::lround(p.max_time / p.dt);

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
        c.sample_interval = static_cast<double>(p.path_sample_interval);
        c.call_steps = !opt.record_path && opt.path_every > 0 ? 1 : 0;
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
        med.cell_start = grid.cell_start.data();
        med.n_entries = static_cast<int>(entries.x.size());
        med.ex = entries.x.data();
        med.ey = entries.y.data();
        med.er = entries.r.data();
        med.er2 = entries.r2.data();
        med.eg = entries.grain.data();
        med.n_grains = static_cast<int>(pg.x.size());
        med.g_x = pg.x.data();
        med.g_y = pg.y.data();
        med.g_reach = pg.reach.data();
        med.g_r2 = pg.r2.data();
        med.g_reach_max = pg.reach_max;
        med.nb_eps = pg.eps;
        med.nb_bound = pg.bound;
        med.nb_margin = neighbour_margin(m, p);
        // What a droplet's bits depend on besides its start and the cells' lists (a recording's
        // key, MediumRecording::key): the parameters as the kernel uses them, the grid's
        // geometry, the start height, the grain count and what is recorded of a result.
        key = {c.np_d, static_cast<double>(c.passes), c.dt, c.h, c.inv_dt, c.gx, c.gy, c.ks, c.kd, c.nRT,
               c.floor_area, c.k_pen, c.H, c.blowup, c.stuck_drop, c.stuck_window, static_cast<double>(max_steps),
               c.sample_interval, c.use_grid ? 1.0 : 0.0, c.periodic ? 1.0 : 0.0, c.W, c.y_lo, c.y_hi,
               c.inv_cell_w, c.inv_cell_h, static_cast<double>(c.nx), static_cast<double>(c.ny), y0,
               static_cast<double>(grains), static_cast<double>(opt.record_path ? 0 : opt.path_every),
               opt.reference_area, p.dt, p.max_time};
    }
    MediumRun(const MediumRun&) = delete;
    MediumRun& operator=(const MediumRun&) = delete;

    BatchKernel kernel(int lanes) const { return lanes == 8 ? kernel8 : lanes == 16 ? kernel16 : kernel32; }

    // Whether droplets of this medium and of o's may share a block: the same constants, that
    // is the same domain and grid geometry (the calls' parameters and options are the same),
    // and the same grain count (a block's touched rows). Compared by bits.
    bool shares_blocks_with(const MediumRun& o) const {
        const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
        return &p == &o.p && &opt == &o.opt && grains == o.grains && max_steps == o.max_steps &&
               c.use_grid == o.c.use_grid && c.periodic == o.c.periodic && c.nx == o.c.nx && c.ny == o.c.ny &&
               same(c.H, o.c.H) && same(c.W, o.c.W) && same(c.inv_w, o.c.inv_w) && same(c.y_lo, o.c.y_lo) &&
               same(c.y_hi, o.c.y_hi) && same(c.inv_cell_w, o.c.inv_cell_w) && same(c.inv_cell_h, o.c.inv_cell_h);
    }

    const SimParams& p;
    const SimOptions& opt;
    const GrainGrid& grid;
    EntryArrays entries;
    PrefilterGrains pg;
    BatchConstants c;
    BatchMedium med;
    BatchKernel kernel8 = nullptr, kernel16 = nullptr, kernel32 = nullptr;
    int widest = 32;
    double H = 1.0, y0 = 0.0;
    std::size_t grains = 0;
    long max_steps = 0;  // lround(max_time / dt): the real time cap
    std::vector<double> key;
};

// Where one start's droplet resumes (core/droplet_recording.hpp): snapshot 'snapshot' of
// 'from', or its whole result when snapshot is the number of snapshots.
struct ResumeFrom {
    const DropletRecording* from = nullptr;
    long snapshot = -1;
};

// Where a block's droplets come from and where their results go.
class StartSource {
public:
    virtual ~StartSource() = default;
    // The next start not yet taken (its index into the source's x0s), if any.
    virtual bool take(std::size_t& k) = 0;
    virtual bool exhausted() const = 0;
    virtual double x0(std::size_t k) const = 0;
    // Start k's droplet ended after 'steps' steps with this result.
    virtual void ended(std::size_t k, DropletResult&& r) = 0;
    // -1, or the step from which the droplets still running are not needed any more
    // (DropletGroupResult::decided_at so far): a lane that reaches it is dropped.
    virtual long cut() const { return -1; }
    // Start k's recording to fill (null: not recorded), and where it resumes (null: afresh).
    virtual DropletRecording* recording(std::size_t k) { (void)k; return nullptr; }
    virtual const ResumeFrom* resume(std::size_t k) const { (void)k; return nullptr; }
    virtual int record_every() const { return 0; }
    // Start k resumed 'steps' steps in (the steps it did not simulate).
    virtual void resumed(std::size_t k, long steps) { (void)k; (void)steps; }
};

class Block;

// Lane 'lane' of 'b' takes the droplet simulate_droplet starts at x0 and height y0, and (cx, cy)
// is its centre of mass (a compact path's first point).
void load_fresh(DropletBatch& b, int lane, const SimParams& p, double x0, double y0, double& cx, double& cy) {
    Droplet d = make_droplet(p, x0, y0);
    compute_forces(p, d);
    centre_of_mass(d, cx, cy);
    b.load(lane, d, cx, cy);
}

// Where a block's lanes take their droplets: the starts of one or more sources in turn, each
// with its medium's run. The media of one feed share blocks (MediumRun::shares_blocks_with).
class Feed {
public:
    void add(StartSource* src, const MediumRun* mr) { parts_.push_back({src, mr}); }
    std::size_t size() const { return parts_.size(); }
    // The next start not yet taken, with its source and medium, if any. Only the feed takes
    // from its sources.
    bool take(StartSource*& src, const MediumRun*& mr, std::size_t& k) {
        std::lock_guard<std::mutex> lock(mu_);
        for (; next_ < parts_.size(); ++next_) {
            if (!parts_[next_].src->take(k)) continue;
            src = parts_[next_].src;
            mr = parts_[next_].mr;
            if (next_ + 1 == parts_.size() && src->exhausted()) done_.store(true, std::memory_order_release);
            return true;
        }
        done_.store(true, std::memory_order_release);
        return false;
    }
    // Every start taken: read by each block after every kernel call, so without a lock.
    bool exhausted() const { return done_.load(std::memory_order_acquire); }

private:
    struct Part {
        StartSource* src;
        const MediumRun* mr;
    };
    std::vector<Part> parts_;
    std::mutex mu_;
    std::size_t next_ = 0;
    std::atomic<bool> done_{false};
};

// What a pooled run counts (DropletPoolStats), from every thread.
struct PoolCounters {
    std::atomic<long> splits{0}, cut{0}, lane_steps{0}, droplet_steps{0};
};

// Lets a block hand half of its droplets to an idle thread (pooled runs only).
class Splitter {
public:
    virtual ~Splitter() = default;
    virtual bool wanted() const = 0;
    virtual void spawn(std::shared_ptr<Block> b) = 0;
    virtual PoolCounters& counters() = 0;
};

// One block of lanes: droplets side by side, each of its own source and medium (media that
// share blocks), refilled from the feed as earlier ones stop; when the feed has no starts left
// and at most half the lanes are live, the live ones move to a narrower block. A droplet's bits
// do not depend on its lane, its neighbours, its block or when it started, so blocks may be
// refilled, narrowed and split in any order without changing a result.
class Block {
public:
    // 'base': the run whose constants the block's media share (any of the feed's).
    Block(const MediumRun& base, int lanes, Feed& feed)
        : base_(base), feed_(feed), L_(lanes), batch_(base.p.np, lanes), stride_(base.grains + 1),
          touched_((static_cast<std::size_t>(lanes) + 1) * stride_, 0), row_(lanes), row_offset_(lanes),
          origin_(lanes, LaneOrigin{0, nullptr, 0, &base}), med_(lanes, &base.med), cap_(lanes, 0.0),
          every_(base.opt.record_path ? 0 : base.opt.path_every), lane_path_(every_ > 0 ? lanes : 0) {
        init_neighbour_lists(batch_.lanes_view());
        for (int lane = 0; lane < L_; ++lane) row_[lane] = idle_row();
    }

    // Every lane takes a start of the feed while it has some; the others idle.
    void fill() {
        for (int lane = 0; lane < L_; ++lane)
            if (take_and_load(lane, lane)) ++live_;
        for (int lane = 0; lane < L_; ++lane)
            if (!batch_.live(lane) && live_ > 0) idle(lane, first_live());
    }

    int live() const { return live_; }

    // Runs until every droplet of the block has ended (or was cut), refilling from the feed.
    void run(Splitter* splitter) {
        std::vector<int> freed;
        while (live_ > 0) {
            BatchLanes& v = batch_.lanes_view();
            for (int lane = 0; lane < L_; ++lane) row_offset_[lane] = row_[lane] * static_cast<int>(stride_);
            v.touched = touched_.data();
            v.touched_row = row_offset_.data();
            v.medium = med_.data();
            v.cap = cap_.data();
            BatchConstants c = base_.c;
            // Each lane's time cap: its group's cut where that comes before the real one (the
            // cap only sets the stop code, and only where no other stop applies, so a droplet
            // stops at the cut at the latest with its bits up to there unchanged). A
            // recording's snapshots fall on each droplet's multiples of its source's 'every'
            // steps, whatever its lane's neighbours: the call ends at the first lane's next one.
            // (A compact path makes every call one step: the loop asks each source once.)
            const StartSource* asked = nullptr;
            long cut = -1;
            const auto cut_of = [&](int lane) {
                if (origin_[lane].src != asked) {
                    asked = origin_[lane].src;
                    cut = asked->cut();
                }
                return cut;
            };
            long next = 0;
            bool seen = false;
            for (int lane = 0; lane < L_; ++lane) {
                long cap = origin_[lane].mr->max_steps;
                if (batch_.live(lane)) {
                    const long at = cut_of(lane);
                    if (at >= 0 && at < cap) cap = at;
                    const long every = origin_[lane].every;
                    if (every > 0) {
                        const long to = every - batch_.steps(lane) % every;
                        next = seen ? std::min(next, to) : to;
                        seen = true;
                    }
                }
                cap_[lane] = static_cast<double>(cap);
            }
            c.track_seen = seen;
            if (seen && c.call_steps != 1) c.call_steps = next;
            const long steps = base_.kernel(L_)(c, v);
            if (splitter) {
                PoolCounters& n = splitter->counters();
                n.lane_steps.fetch_add(steps * L_, std::memory_order_relaxed);
                n.droplet_steps.fetch_add(steps * live_, std::memory_order_relaxed);
            }
            freed.clear();
            for (int lane = 0; lane < L_; ++lane) {
                if (!batch_.live(lane)) continue;
                const int code = batch_.stop(lane);
                const long s = batch_.steps(lane);
                // simulate_droplet's order: a failed step takes no sample, the others may.
                if (every_ > 0 && code != static_cast<int>(Stop::non_finite) &&
                    code != static_cast<int>(Stop::blow_up) && s % every_ == 0)
                    lane_path_[lane].push_back(
                        {static_cast<double>(s) * base_.p.dt, batch_.sample_x(lane), batch_.sample_y(lane)});
                if (code == 0) {
                    const long every = origin_[lane].every;
                    if (every > 0 && s % every == 0) snapshot(lane);
                    continue;
                }
                if (!(code == static_cast<int>(Stop::time_cap) && s < origin_[lane].mr->max_steps)) finish(lane);
                else if (splitter) splitter->counters().cut.fetch_add(1, std::memory_order_relaxed);
                freed.push_back(lane);  // ended, or reached the cut (the cap above)
            }
            // Droplets past their group's cut as it is now (ends above may have lowered it, so
            // every source is asked again) are not needed.
            asked = nullptr;
            for (int lane = 0; lane < L_; ++lane) {
                if (!batch_.live(lane) || batch_.stop(lane) != 0) continue;
                const long at = cut_of(lane);
                if (at >= 0 && batch_.steps(lane) >= at) {
                    freed.push_back(lane);
                    if (splitter) splitter->counters().cut.fetch_add(1, std::memory_order_relaxed);
                }
            }
            for (int lane : freed) {
                if (!take_and_load(lane, row_[lane])) {
                    batch_.set_live(lane, false);
                    row_[lane] = idle_row();
                    --live_;
                }
            }
            if (live_ == 0) break;
            const int some_live = first_live();
            for (int lane : freed)
                if (!batch_.live(lane)) idle(lane, some_live);
            if (!feed_.exhausted()) continue;
            if (splitter && live_ >= 2 && splitter->wanted()) {
                // An idle thread takes the later half of the live droplets.
                splitter->spawn(split_off(live_ / 2));
                splitter->counters().splits.fetch_add(1, std::memory_order_relaxed);
            }
            if (L_ > 8 && live_ <= L_ / 2) narrow();
        }
    }

private:
    int idle_row() const { return static_cast<int>(touched_.size() / stride_) - 1; }
    int first_live() const {
        for (int lane = 0; lane < L_; ++lane)
            if (batch_.live(lane)) return lane;
        return -1;
    }

    // The lane's droplet is now of 'mr's medium (its list emptied if it was of another).
    void set_medium(int lane, const MediumRun* mr) {
        if (med_[lane] != &mr->med) empty_neighbour_list(batch_.lanes_view(), lane);
        origin_[lane].mr = mr;
        med_[lane] = &mr->med;
    }

    // Lane 'lane' (touched row r) takes the next start whose droplet is to run, if any: afresh,
    // or resumed from a recording; a start whose recorded result stands ends at once.
    bool take_and_load(int lane, int r) {
        StartSource* src;
        const MediumRun* mr;
        std::size_t k;
        while (feed_.take(src, mr, k)) {
            const ResumeFrom* from = src->resume(k);
            DropletRecording* rec = src->recording(k);
            if (from && from->snapshot == static_cast<long>(from->from->steps.size())) {
                if (rec) *rec = *from->from;
                src->resumed(k, from->from->result->steps);
                src->ended(k, DropletResult(*from->from->result));
                continue;
            }
            origin_[lane].start = k;
            origin_[lane].src = src;
            origin_[lane].every = src->record_every();
            set_medium(lane, mr);
            row_[lane] = r;
            std::uint8_t* touched = touched_.data() + static_cast<std::size_t>(r) * stride_;
            if (from) {
                resume(lane, *from, rec, touched);
                return true;
            }
            double cx, cy;
            load_fresh(batch_, lane, mr->p, src->x0(k), mr->y0, cx, cy);
            if (every_ > 0) lane_path_[lane] = {{0.0, cx, cy}};
            std::memset(touched, 0, stride_);
            if (rec) snapshot(lane);
            return true;
        }
        return false;
    }

    // The lane continues the recorded droplet from its snapshot, and its recording (if any)
    // starts as a copy of the recorded one up to there.
    void resume(int lane, const ResumeFrom& from, DropletRecording* rec, std::uint8_t* touched) {
        const DropletRecording& d = *from.from;
        const std::size_t grains = base_.grains;
        const std::size_t j = static_cast<std::size_t>(from.snapshot), size = DropletBatch::saved_lane_size(base_.p.np);
        batch_.restore_lane(lane, d.state.data() + j * size);
        std::memcpy(touched, d.touched.data() + j * grains, grains);
        touched[grains] = 0;
        if (every_ > 0) lane_path_[lane].assign(d.path.begin(), d.path.begin() + static_cast<long>(d.path_points[j]));
        origin_[lane].src->resumed(origin_[lane].start, d.steps[j]);
        if (!rec) return;
        rec->steps.assign(d.steps.begin(), d.steps.begin() + static_cast<long>(j) + 1);
        rec->state.assign(d.state.begin(), d.state.begin() + static_cast<long>((j + 1) * size));
        rec->touched.assign(d.touched.begin(), d.touched.begin() + static_cast<long>((j + 1) * grains));
        rec->path_points.assign(d.path_points.begin(), d.path_points.begin() + static_cast<long>(j) + 1);
        rec->box.assign(d.box.begin(), d.box.begin() + static_cast<long>(4 * (j + 1)));
        rec->path.assign(d.path.begin(), d.path.begin() + static_cast<long>(d.path_points[j]));
    }

    // The lane's droplet as its recording's next snapshot (DropletRecording), and its seen box
    // emptied for the next interval.
    void snapshot(int lane) {
        DropletRecording* rec = origin_[lane].src->recording(origin_[lane].start);
        if (!rec) return;
        rec->steps.push_back(batch_.steps(lane));
        const std::size_t size = DropletBatch::saved_lane_size(base_.p.np), at = rec->state.size();
        rec->state.resize(at + size);
        batch_.save_lane(lane, rec->state.data() + at);
        const std::uint8_t* touched = touched_.data() + static_cast<std::size_t>(row_[lane]) * stride_;
        rec->touched.insert(rec->touched.end(), touched, touched + base_.grains);
        for (double b : {batch_.seen_x0(lane), batch_.seen_x1(lane), batch_.seen_y0(lane), batch_.seen_y1(lane)})
            rec->box.push_back(b);
        if (every_ > 0) {
            const std::vector<PathPoint>& path = lane_path_[lane];
            rec->path.insert(rec->path.end(), path.begin() + static_cast<long>(rec->path.size()), path.end());
        }
        rec->path_points.push_back(rec->path.size());
        batch_.reset_seen(lane);
    }

    // An idle lane computes a copy of a live droplet (finite, ordinary numbers, on the live
    // droplet's medium); its results are ignored and it writes its touched grains to the idle row.
    void idle(int lane, int copy_of) {
        batch_.copy_lane(lane, batch_, copy_of);
        batch_.set_live(lane, false);
        set_medium(lane, origin_[copy_of].mr);
        row_[lane] = idle_row();
    }

    void finish(int lane) {
        const std::size_t k = origin_[lane].start;
        StartSource& src = *origin_[lane].src;
        const MediumRun& mr = *origin_[lane].mr;
        DropletResult res;
        res.x0 = src.x0(k);
        res.reference_area = mr.opt.reference_area;
        res.pressure_clamps = batch_.clamps(lane);
        const long s = batch_.steps(lane);
        finish_result(res, static_cast<Stop>(batch_.stop(lane)), s, batch_.path(lane), batch_.area_min(lane),
                      batch_.area_max(lane), touched_.data() + static_cast<std::size_t>(row_[lane]) * stride_,
                      mr.grains, mr.p, mr.H);
        if (every_ > 0) {
            end_compact_path(lane_path_[lane], s, mr.p.dt, batch_.sample_x(lane), batch_.sample_y(lane));
            res.path = std::move(lane_path_[lane]);
        }
        if (DropletRecording* rec = src.recording(k)) {
            rec->result = std::make_shared<const DropletResult>(res);
            rec->end_box[0] = batch_.seen_x0(lane);
            rec->end_box[1] = batch_.seen_x1(lane);
            rec->end_box[2] = batch_.seen_y0(lane);
            rec->end_box[3] = batch_.seen_y1(lane);
        }
        src.ended(k, std::move(res));
    }

    // Moves live lane 'from' of this block into lane 'to' of 'b' (whose lists are empty),
    // touched row, path, source and medium with it.
    void move_lane(Block& b, int to, int from) {
        b.batch_.copy_lane(to, batch_, from);
        if (every_ > 0) b.lane_path_[to] = std::move(lane_path_[from]);
        b.origin_[to] = origin_[from];
        b.med_[to] = med_[from];
        b.row_[to] = to;
        std::memcpy(b.touched_.data() + static_cast<std::size_t>(to) * stride_,
                    touched_.data() + static_cast<std::size_t>(row_[from]) * stride_, stride_);
    }

    // The live droplets into the narrowest block that holds them (their own rows kept).
    void narrow() {
        const int narrow = lanes_for(static_cast<std::size_t>(live_), L_);
        DropletBatch nb(base_.p.np, narrow);
        init_neighbour_lists(nb.lanes_view());
        std::vector<int> nrow(static_cast<std::size_t>(narrow), idle_row());
        std::vector<LaneOrigin> norigin(static_cast<std::size_t>(narrow), LaneOrigin{0, nullptr, 0, &base_});
        std::vector<const BatchMedium*> nmed(static_cast<std::size_t>(narrow), &base_.med);
        std::vector<std::vector<PathPoint>> npath(every_ > 0 ? static_cast<std::size_t>(narrow) : 0);
        int k = 0;
        for (int lane = 0; lane < L_; ++lane) {
            if (!batch_.live(lane)) continue;
            nb.copy_lane(k, batch_, lane);
            if (every_ > 0) npath[k] = std::move(lane_path_[lane]);
            nrow[k] = row_[lane];
            norigin[k] = origin_[lane];
            nmed[k] = med_[lane];
            ++k;
        }
        for (int lane = k; lane < narrow; ++lane) {
            nb.copy_lane(lane, nb, 0);
            nb.set_live(lane, false);
            norigin[lane].mr = norigin[0].mr;
            nmed[lane] = nmed[0];
        }
        batch_ = std::move(nb);
        row_ = std::move(nrow);
        origin_ = std::move(norigin);
        med_ = std::move(nmed);
        lane_path_ = std::move(npath);
        row_offset_.resize(static_cast<std::size_t>(narrow));
        cap_.resize(static_cast<std::size_t>(narrow));
        L_ = narrow;
    }

    // A new block with the last 'count' live droplets of this one, which idles their lanes.
    std::shared_ptr<Block> split_off(int count) {
        auto b = std::make_shared<Block>(base_, lanes_for(static_cast<std::size_t>(count), L_), feed_);
        std::vector<int> moved;
        for (int lane = L_ - 1; lane >= 0 && static_cast<int>(moved.size()) < count; --lane)
            if (batch_.live(lane)) moved.push_back(lane);
        std::reverse(moved.begin(), moved.end());
        for (std::size_t j = 0; j < moved.size(); ++j) move_lane(*b, static_cast<int>(j), moved[j]);
        b->live_ = count;
        for (int lane = count; lane < b->L_; ++lane) b->idle(lane, 0);
        live_ -= count;
        for (int lane : moved) batch_.set_live(lane, false);
        const int some_live = first_live();
        for (int lane : moved) idle(lane, some_live);
        return b;
    }

    const MediumRun& base_;
    Feed& feed_;
    int L_;
    DropletBatch batch_;
    std::size_t stride_;
    // touched rows: one per lane of the first (widest) block, plus one for idle lanes (the last)
    std::vector<std::uint8_t> touched_;
    std::vector<int> row_, row_offset_;
    // Per lane: where its droplet comes from; its medium's broadphase (&origin_[lane].mr->med,
    // in the array the kernel reads, BatchLanes::medium); the time cap of the next kernel call
    // (BatchLanes::cap).
    struct LaneOrigin {
        std::size_t start;     // the start's index in its source
        StartSource* src;
        long every;            // src->record_every()
        const MediumRun* mr;   // the medium's run
    };
    std::vector<LaneOrigin> origin_;
    std::vector<const BatchMedium*> med_;
    std::vector<double> cap_;
    // The compact path of each lane's droplet (SimOptions::path_every), as simulate_droplet's.
    int every_;
    std::vector<std::vector<PathPoint>> lane_path_;
    int live_ = 0;
};

// One block of a simulate_droplets call: its share of the starts, in order.
class ListSource final : public StartSource {
public:
    ListSource(std::span<const double> x0s, std::vector<std::size_t> which, DropletResult* out)
        : x0s_(x0s), which_(std::move(which)), out_(out) {}
    bool take(std::size_t& k) override {
        if (next_ == which_.size()) return false;
        k = which_[next_++];
        return true;
    }
    bool exhausted() const override { return next_ == which_.size(); }
    double x0(std::size_t k) const override { return x0s_[k]; }
    void ended(std::size_t k, DropletResult&& r) override { out_[k] = std::move(r); }

private:
    std::span<const double> x0s_;
    std::vector<std::size_t> which_;
    std::size_t next_ = 0;
    DropletResult* out_;
};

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
    const MediumRun mr(m, grid, p, opt);
    std::vector<DropletResult> out(x0s.size());
    const std::size_t n = x0s.size();
    const std::size_t per_block = kStartsPerLane * static_cast<std::size_t>(mr.widest);
    const std::size_t blocks = (n + per_block - 1) / per_block;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t b = r.begin(); b != r.end(); ++b) {
                              std::vector<std::size_t> which;
                              for (std::size_t k = b; k < n; k += blocks) which.push_back(k);
                              const int lanes = lanes_for(which.size(), mr.widest);
                              ListSource src(x0s, std::move(which), out.data());
                              Feed feed;
                              feed.add(&src, &mr);
                              Block block(mr, lanes, feed);
                              block.fill();
                              block.run(nullptr);
                          }
                      });
    return out;
}

// ---- Pooled groups (simulate_droplet_groups) ----
//
// A search evaluates a batch of candidates: a medium each, its droplets from the objective's
// starts. The pool shares out work at the block level: blocks are TBB tasks, each refilling
// its lanes from its feed (a group's starts, or those of several small groups in turn, whose
// media share BatchConstants and each lane reads its own BatchMedium), and a block that has no
// starts left to refill from, while some thread has nothing to do, hands the later half of
// its live droplets to a new task (a split). Splitting, narrowing and refilling only move
// droplets between lanes, which never changes a droplet's bits.
//
// A stop rule (DropletGroupStop) makes the group's result a function of its droplets alone,
// whatever the schedule: the decision step D is the first step s such that the droplets that
// ended within s steps meet the rule. The pool learns of ends in any order, so it keeps a
// tentative D* (the first such step among the ends seen so far), which only comes down, and
// runs every other droplet of the group until it ends or reaches D*: lanes run with D* as
// their time cap, which stops them exactly there with their bits up to it unchanged, and
// droplets not yet started still start. When the group is done, D* is D: any droplet that
// ended within D steps was seen (it ran that far), and every droplet that did not has reached
// D. The results kept are exactly those of the droplets that ended within D steps.

namespace {

// A group's shared state: its starts, handed out to whichever block asks, its results, and
// its decision (DropletGroupStop). Blocks of the group on several threads report here.
class GroupSource final : public StartSource {
public:
    GroupSource(const DropletGroup& g, DropletGroupResult& out) : g_(g), out_(out) {
        const std::size_t n = g.x0s.size();
        out_.drops.assign(n, DropletResult{});
        out_.ended.assign(n, 0);
        out_.decided_at = -1;
        out_.resumed.assign(n, 0);
        end_step_.assign(n, -1);
    }
    // Before any block runs, for a group on the batch kernel: its recording's slots, and where
    // each start resumes from the group's resume recording where it is compatible.
    void prepare(const MediumRun& mr, const GrainGrid& grid) {
        const std::size_t n = g_.x0s.size();
        if (g_.record) {
            MediumRecording& r = *g_.record;
            r.grid = grid;
            r.key = mr.key;
            r.drops.assign(n, DropletRecording{});
            for (std::size_t k = 0; k < n; ++k) r.drops[k].x0 = g_.x0s[k];
        }
        const MediumRecording* from = g_.resume;
        if (!from || from->key != mr.key || from->grid.nx != grid.nx || from->grid.ny != grid.ny ||
            from->grid.cell_start.size() != grid.cell_start.size())
            return;
        // The fresh droplet at a start must be the recorded snapshot 0 (the same ring): it
        // checks what the key leaves out of the parameters (R0, max_stretch, ...).
        const SimParams& p = mr.p;
        const std::size_t size = DropletBatch::saved_lane_size(p.np);
        DropletBatch probe(p.np, 8);
        std::vector<double> fresh(size);
        const ChangedCells changed(from->grid, grid);
        resume_.assign(n, ResumeFrom{});
        for (std::size_t k = 0; k < n; ++k) {
            const double x0 = g_.x0s[k];
            const DropletRecording* d = nullptr;
            for (const DropletRecording& c : from->drops)
                if (std::memcmp(&c.x0, &x0, sizeof(double)) == 0 && !c.steps.empty()) d = &c;
            if (!d) continue;
            double cx, cy;
            load_fresh(probe, 0, p, x0, mr.y0, cx, cy);
            probe.save_lane(0, fresh.data());
            if (std::memcmp(fresh.data(), d->state.data(), size * sizeof(double)) != 0) continue;
            resume_[k] = {d, resume_step(*d, changed)};
            if (resume_[k].snapshot == static_cast<long>(d->steps.size())) ++reused_;
        }
    }
    // The starts whose droplets will run (the others take their recorded results).
    std::size_t to_run() const { return g_.x0s.size() - reused_; }
    DropletRecording* recording(std::size_t k) override { return g_.record ? &g_.record->drops[k] : nullptr; }
    const ResumeFrom* resume(std::size_t k) const override {
        return k < resume_.size() && resume_[k].snapshot > 0 ? &resume_[k] : nullptr;
    }
    int record_every() const override { return g_.record ? std::max(1, g_.record_every) : 0; }
    void resumed(std::size_t k, long steps) override { out_.resumed[k] = steps; }
    bool take(std::size_t& k) override {
        std::lock_guard<std::mutex> lock(mu_);
        if (next_ == g_.x0s.size()) return false;
        k = next_++;
        return true;
    }
    bool exhausted() const override {
        std::lock_guard<std::mutex> lock(mu_);
        return next_ == g_.x0s.size();
    }
    double x0(std::size_t k) const override { return g_.x0s[k]; }
    long cut() const override { return cut_.load(std::memory_order_acquire); }
    void ended(std::size_t k, DropletResult&& r) override {
        std::lock_guard<std::mutex> lock(mu_);
        end_step_[k] = r.steps;
        out_.drops[k] = std::move(r);
        if (g_.stop.stuck > 0 || g_.stop.failed) decide();
    }
    // After every block has finished: which results stand (all, or those ended by the decision).
    void close() {
        const long d = cut_.load();
        out_.decided_at = d;
        for (std::size_t k = 0; k < end_step_.size(); ++k) {
            const bool ended = end_step_[k] >= 0 && (d < 0 || end_step_[k] <= d);
            out_.ended[k] = ended ? 1 : 0;
            if (!ended) {
                const double x0 = g_.x0s[k];
                out_.drops[k] = DropletResult{};
                out_.drops[k].x0 = x0;
            }
        }
    }

private:
    // The decision step: the first step (of the droplets' own counts) by which the droplets
    // that ended meet the rule. Ends are seen in any order; the step only ever comes down, and
    // every droplet runs until it ends or reaches it, so it does not depend on the schedule.
    void decide() {
        std::vector<std::pair<long, Status>> ends;
        for (std::size_t k = 0; k < end_step_.size(); ++k)
            if (end_step_[k] >= 0) ends.push_back({end_step_[k], out_.drops[k].status});
        std::sort(ends.begin(), ends.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        int stuck = 0, failed = 0;
        for (std::size_t i = 0; i < ends.size();) {
            const long s = ends[i].first;
            for (; i < ends.size() && ends[i].first == s; ++i) {
                stuck += ends[i].second == Status::stuck;
                failed += ends[i].second == Status::failed;
            }
            if ((g_.stop.failed && failed > 0) || (g_.stop.stuck > 0 && stuck >= g_.stop.stuck)) {
                const long now = cut_.load();
                if (now < 0 || s < now) cut_.store(s, std::memory_order_release);
                return;
            }
        }
    }

    const DropletGroup& g_;
    DropletGroupResult& out_;
    std::vector<ResumeFrom> resume_;
    std::size_t reused_ = 0;
    mutable std::mutex mu_;
    std::size_t next_ = 0;
    std::vector<long> end_step_;
    std::atomic<long> cut_{-1};
};

// The threads' share of a pooled run: tasks of every group's blocks, and which are waiting.
class Pool final : public Splitter {
public:
    explicit Pool(int threads) : threads_(threads) {}
    bool wanted() const override {
        return pending_.load(std::memory_order_relaxed) == 0 && running_.load(std::memory_order_relaxed) < threads_;
    }
    void spawn(std::shared_ptr<Block> b) override {
        run([this, b] { b->run(this); });
    }
    template <class F>
    void run(F f) {
        pending_.fetch_add(1);
        tasks_->run([this, f] {
            pending_.fetch_sub(1);
            running_.fetch_add(1);
            struct Done {
                std::atomic<int>& r;
                ~Done() { r.fetch_sub(1); }
            } done{running_};
            f();
        });
    }
    void wait() { tasks_->wait(); }
    PoolCounters& counters() override { return counters_; }

private:
    int threads_;
    std::atomic<int> pending_{0}, running_{0};
    PoolCounters counters_;
    // Waited for before the pool ends (a task_group's own destructor may throw).
    std::unique_ptr<tbb::task_group> tasks_ = std::make_unique<tbb::task_group>();
};

}  // namespace

std::vector<DropletGroupResult> simulate_droplet_groups(std::span<const DropletGroup> groups, const SimParams& p,
                                                        const SimOptions& opt, DropletPoolStats* stats) {
    p.validate();
    validate_batch_options(opt);
    SimOptions o = opt;
    if (o.measure_area_ratio && o.reference_area == 0.0) o.reference_area = equilibrium_area(p);
    const std::size_t G = groups.size();
    std::vector<DropletGroupResult> out(G);
    std::vector<std::unique_ptr<GroupSource>> sources(G);
    std::vector<std::unique_ptr<GrainGrid>> grids(G);
    std::vector<std::unique_ptr<MediumRun>> runs(G);
    // As simulate_droplets: recordings and groups of so few starts that a block of 8 lanes
    // would be mostly idle run on the scalar kernel, a task per droplet.
    const auto scalar = [&](std::size_t g) {
        return o.record_path || o.record_area_every > 0 || (o.lanes == 0 && groups[g].x0s.size() < kBatchMinStarts);
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, G, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t g = r.begin(); g != r.end(); ++g) {
            sources[g] = std::make_unique<GroupSource>(groups[g], out[g]);
            grids[g] = std::make_unique<GrainGrid>(build_grain_grid(*groups[g].medium));
            if (!scalar(g)) {
                runs[g] = std::make_unique<MediumRun>(*groups[g].medium, *grids[g], p, o);
                sources[g]->prepare(*runs[g], *grids[g]);
            }
        }
    });
    const int threads = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()),
                              tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    Pool pool(std::max(1, threads));
    // The groups on the batch kernel, in order, into feeds. A group with droplets enough to
    // fill a block of the widest lanes has a feed of its own; the smaller ones (a racing
    // round's few starts, a resumed group's few droplets left to run) share feeds, of media
    // that share blocks, whose blocks refill their lanes from the feed's groups in turn.
    // Mixing media costs the lanes of a block their shared grid in cache: the default search,
    // whose groups fill blocks, ran 1.026 times as long with every group in one feed.
    struct FeedPlan {
        std::unique_ptr<Feed> feed;
        const MediumRun* base;  // its first group's run
        std::size_t live;       // droplets that will run
        bool shared;            // small groups' (otherwise one group's own)
    };
    std::vector<FeedPlan> feeds;
    for (std::size_t g = 0; g < G; ++g) {
        GroupSource* src = sources[g].get();
        const std::size_t n = groups[g].x0s.size();
        if (scalar(g)) {
            const Medium* m = groups[g].medium;
            const GrainGrid* grid = grids[g].get();
            for (std::size_t k = 0; k < n; ++k)
                pool.run([src, m, grid, &p, &o] {
                    std::size_t taken;
                    if (src->take(taken)) src->ended(taken, simulate_droplet(*m, *grid, p, src->x0(taken), o));
                });
            continue;
        }
        const MediumRun* mr = runs[g].get();
        const bool own = src->to_run() >= static_cast<std::size_t>(mr->widest);
        std::size_t f = 0;
        while (!own && f < feeds.size() && !(feeds[f].shared && feeds[f].base->shares_blocks_with(*mr))) ++f;
        if (own || f == feeds.size()) {
            f = feeds.size();
            feeds.push_back({std::make_unique<Feed>(), mr, 0, !own});
        }
        feeds[f].feed->add(src, mr);
        feeds[f].live += src->to_run();  // a resumed group's recorded results take no lane
    }
    // As many blocks per feed as simulate_droplets would make for its droplets that will run,
    // but for a shared feed one per thread while its droplets fill their lanes (the few
    // droplets of each of its groups would otherwise start on one thread).
    const std::size_t T = static_cast<std::size_t>(std::max(1, threads));
    for (const FeedPlan& plan : feeds) {
        const MediumRun* mr = plan.base;
        Feed* feed = plan.feed.get();
        const std::size_t W = static_cast<std::size_t>(mr->widest), per_block = kStartsPerLane * W;
        const std::size_t live = std::max<std::size_t>(1, plan.live);
        std::size_t blocks = (live + per_block - 1) / per_block;
        if (plan.shared) blocks = std::min((live + W - 1) / W, std::max(blocks, T));
        blocks = std::max<std::size_t>(1, blocks);
        for (std::size_t b = 0; b < blocks; ++b)
            pool.run([feed, mr, live, blocks, pp = &pool] {
                if (feed->exhausted()) return;
                Block block(*mr, lanes_for((live + blocks - 1) / blocks, mr->widest), *feed);
                block.fill();
                block.run(pp);
            });
    }
    pool.wait();
    for (std::size_t g = 0; g < G; ++g) sources[g]->close();
    if (stats) {
        for (const DropletGroupResult& r : out)
            for (long s : r.resumed) stats->resumed_steps += s;
        const PoolCounters& n = pool.counters();
        stats->splits += n.splits.load();
        stats->droplets_cut += n.cut.load();
        stats->lane_steps += n.lane_steps.load();
        stats->droplet_steps += n.droplet_steps.load();
        for (const FeedPlan& plan : feeds)
            if (plan.feed->size() > 1) stats->groups_shared += static_cast<long>(plan.feed->size());
    }
    return out;
}

}  // namespace droptort
