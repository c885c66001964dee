// The batch kernel: the scalar kernel's step (core/integrator.cpp, constraints.cpp,
// collisions.cpp, forces.cpp) and simulate_droplet's per-step measurements, for L droplets
// side by side. Included by core/batch_kernel_{sse2,avx2,avx512}.cpp inside an anonymous
// namespace, so every function here has internal linkage in each instruction set's copy.
//
// SIMD approach: plain loops over the lanes, marked '#pragma omp simd' (-fopenmp-simd, no
// OpenMP runtime), which GCC vectorizes at the translation unit's instruction set. Chosen over
// std::experimental::simd and xsimd because the loops are ordinary C++ whose value per lane is
// defined by the language alone: whatever the vectorizer does (or fails to do), each lane
// computes exactly the scalar expression, and the same source serves SSE2, AVX2 and AVX-512.
//
// Bit-identity with the scalar kernel, lane by lane, rests on:
// - the same operations in the same order per lane (every expression below is the scalar
//   one, with the same parenthesisation), no FMA contraction (-ffp-contract=off), no
//   reassociation (no -ffast-math; a loop over lanes never reduces across lanes);
// - only correctly rounded IEEE operations (+ - * / sqrt, floor, compares), whose vector and
//   scalar forms give the same bits;
// - a scalar branch becomes "compute both, select": `pick(over, ax1, ax)` keeps the old value
//   bit for bit where the scalar code skipped the update (adding zero instead would turn
//   -0.0 into +0.0 and is not the same for NaN). pick (below) selects by bit masks rather
//   than with ?: so that no instruction set turns a select into a masked store or a branch;
// - collisions per point and lane in candidate order, by a scalar copy of resolve_point,
//   for the points a prefilter flags; the prefilter flags every point resolve_point would
//   move (it runs resolve_point's own test, on the same doubles, against a per-lane list of
//   the grain images near the droplet that provably holds every image the point can be in;
//   see rebuild_list), and a flagged point in no grain resolves nothing;
// Conditions combine with & and | rather than && and ||: the same truth values without the
// short-circuit branches that would keep GCC from vectorizing a loop.
// Intermediate values computed for lanes that the scalar code would not compute (a sqrt of
// zero, a division by zero) are never selected.
//
// Where the time goes (AVX-512 on an AMD EPYC of the Zen 5 family, 32 lanes, one thread,
// BM_batch, rdtsc around every phase, the timers' cost included): at 45 grains the constraint
// passes take 43% of a step, the collisions 36% (of it the scalar resolutions 12%), forces 10%,
// measurements 7%, the kicks and drift 3%; at 284 grains constraints 32%, collisions 53%
// (the scalar resolutions 31%), forces 7%, measurements 5%. The constraint passes are bound by
// the divider (a square root and a division per spring and lane, the passes a serial chain per
// lane; GCC's loop is the arithmetic, the loads and stores and one mask, nothing else), and
// cannot skip it where a spring is slack: a spring is stretched past lmax (over) in 92% of
// spring-lanes, and in 99.2% of blocks of 8 at least one lane is (every pass alike; counted
// with temporary instrumentation). At 284 grains about 28% of point-lanes are flagged and take
// the scalar resolution, about 14 ns per flagged lane: its square root and two divisions in a
// chain, and the branches on which candidates a point is in.
// Variants of the scalar resolution measured slower at 284 grains: each cell's candidates in
// 4-entry groups tested into a bit mask (padded with entries nothing is inside: 12.6 -> 15.9
// ns; again with the resolutions back to back, the cells unpadded and the mask taken from its
// first hit, 3 alternating rounds: 12.5 -> 14.6 ns), and an entry's x, y, r2 and r side by side
// in one array (12.6 -> 13.1 ns). A flagged point meets 3.3 candidates and 1.03 hits on average
// there, and a droplet's neighbouring points tend to meet the same candidate, so the branches of
// the plain loop predict well. Resolving lane by lane, each lane's flagged rows in ring order,
// instead of row by row was no faster (3 alternating rounds: 1.01-1.02 of the time at 45
// grains, 1.00-1.02 at 284).
// What changed for speed, each bit-identical by the rules above:
// - pick instead of ?: on stored values: AVX2 had turned the constraint and spring loops'
//   selects into masked stores, which held the constraint passes at a quarter of the
//   divider's rate (SSE2 had left them scalar);
// - the per-lane neighbour lists (rebuild_list) instead of a fine-cell prefilter whose lookup
//   gathered every point's cell and entries lane by lane;
// - compute_forces' gravity, springs and area in one pass (spring_row);
// - the flagged lanes' grid cells in a vector loop (kCellsAtOnce), so that the scalar path of a
//   flagged lane starts from its cell's candidate range;
// - every row's prefilter before any scalar resolution (kRowsAtOnce), the resolutions back to
//   back in a function of their own (resolve_rows), whose chain GCC keeps in registers.
// Tried and slower here: carrying the constraint's shared point in registers over lane blocks of 8
// or 16 (a serial chain too short to hide the divider's latency), or over all 32 lanes in 8-double
// vector types (the same bits, half the stores: 0.77 -> 0.86 ns per lane, spring and pass, timed
// alone), splitting the passes into a position loop and a velocity loop, 64 lanes (the constraint
// passes alone, timed apart from the rest at 8, 16, 32 and 64 lanes: 2.3, 1.2, 0.77 and 1.1-1.2 ns
// per lane, spring and pass, against BM_divider's 0.39: more lanes than 32 do not bring them nearer
// the divider's rate), testing a point's candidates eight at a time into a bit mask, and resolving
// contacts for eight flagged points at once with vector arithmetic (the copying in and out costs
// more than the scalar divisions).
// Nor, without copying, in place in the lanes: a point in exactly one entry of its lane's
// list, pushed out to where it is in no other, resolved with resolve_point's expressions for
// a block's 8 lanes at once (provably what resolve_point does there), took 96% of the scalar
// resolutions at 284 grains, yet ran 9.8 -> 12.9 ns per point-step at 45 grains and 14.3 ->
// 19.9 at 284 (AVX-512, 32 lanes, one thread) even as a pass of its own after the prefilter,
// and slower still inside the point loop: with about two candidates per block of 8, the
// vector square root and divisions, and the bookkeeping for every block, cost more than
// the scalar path's.

// pick(c, a, b) is c ? a : b, by bits: a mask from the condition, then and / and-not / or on
// the bit patterns. The result is one of the two inputs unchanged, exactly as the ternary, but
// the lane loop has no ?: on a stored value: GCC lowers `p[l] = c ? v : p[l]` to a branch,
// sinks v's computation into it, and then if-converts the store into a masked store
// (vmaskmovpd with AVX2, which AMD cores run slowly and never forward to a later load) or, with
// SSE2, which has no masked store, leaves the loop scalar. A bit select has no branch to sink
// into, so every instruction set gets plain loads, blends (SSE2: and / andn / or) and stores.
// The mask comes from a double ?: of two constants (all ones, a NaN pattern that no arithmetic
// ever sees, or +0.0), which SSE2 can vectorize; a bool converted to a 64-bit integer it cannot.
inline double pick(bool c, double a, double b) {
    const std::uint64_t m =
        __builtin_bit_cast(std::uint64_t, c ? __builtin_bit_cast(double, ~std::uint64_t{0}) : 0.0);
    const std::uint64_t ua = __builtin_bit_cast(std::uint64_t, a);
    const std::uint64_t ub = __builtin_bit_cast(std::uint64_t, b);
    return __builtin_bit_cast(double, (ua & m) | (ub & ~m));
}

// Half kick + drift (integrator.cpp): element-wise, so one loop over every point and lane.
template <int L>
void kick_drift(const BatchConstants& c, const BatchLanes& b) {
    const double h = c.h, dt = c.dt;
    const int m = c.np * L;
    double* __restrict x = b.x;
    double* __restrict y = b.y;
    double* __restrict vx = b.vx;
    double* __restrict vy = b.vy;
    const double* __restrict fx = b.fx;
    const double* __restrict fy = b.fy;
#pragma omp simd
    for (int k = 0; k < m; ++k) {
        vx[k] += h * fx[k];
        vy[k] += h * fy[k];
        x[k] += dt * vx[k];
        y[k] += dt * vy[k];
    }
}

// Provot passes (constraints.cpp). The scalar code carries the shared point in registers; that
// is the same as reading and writing both ends of every spring in spring order, done here.
template <int L>
void constraints(const BatchConstants& c, const BatchLanes& b) {
    const int n = c.np;
    const double inv_dt = c.inv_dt;
    for (int pass = 0; pass < c.passes; ++pass) {
        for (int i = 0; i < n; ++i) {
            const int j = i + 1 == n ? 0 : i + 1;
            double* __restrict xi = b.x + i * L;
            double* __restrict yi = b.y + i * L;
            double* __restrict xj = b.x + j * L;
            double* __restrict yj = b.y + j * L;
            double* __restrict vxi = b.vx + i * L;
            double* __restrict vyi = b.vy + i * L;
            double* __restrict vxj = b.vx + j * L;
            double* __restrict vyj = b.vy + j * L;
            const double* __restrict half_lmax = b.half_lmax + i * L;
            const double* __restrict lmax2 = b.lmax2 + i * L;
#pragma omp simd
            for (int l = 0; l < L; ++l) {
                const double ax = xi[l], ay = yi[l], bx = xj[l], by = yj[l];
                const double rx = bx - ax, ry = by - ay;
                const double len2 = rx * rx + ry * ry;
                const bool over = len2 > lmax2[l];
                const double s = 0.5 - half_lmax[l] / std::sqrt(len2);
                const double cx = s * rx, cy = s * ry;
                const double ax1 = ax + cx, ay1 = ay + cy, bx1 = bx - cx, by1 = by - cy;
                const double vxi0 = vxi[l], vyi0 = vyi[l], vxj0 = vxj[l], vyj0 = vyj[l];
                const double vxi1 = vxi0 + cx * inv_dt, vyi1 = vyi0 + cy * inv_dt;
                const double vxj1 = vxj0 - cx * inv_dt, vyj1 = vyj0 - cy * inv_dt;
                xi[l] = pick(over, ax1, ax);
                yi[l] = pick(over, ay1, ay);
                xj[l] = pick(over, bx1, bx);
                yj[l] = pick(over, by1, by);
                vxi[l] = pick(over, vxi1, vxi0);
                vyi[l] = pick(over, vyi1, vyi0);
                vxj[l] = pick(over, vxj1, vxj0);
                vyj[l] = pick(over, vyj1, vyj0);
            }
        }
    }
}

// The contact prefilter's per-lane lists. Lane l's list holds every grain image of the
// broadphase (GrainGrid::all: the grains, and when periodic their images at -W and +W, in
// the frame x in [0, W)) whose disc, widened by 2 nb_eps, reaches the lane's region: its box
// [x0, x1] x [y0, y1] in the droplet's own (unwrapped) x, taken into the [0, W) frame. The
// prefilter tests a point exactly as resolve_point does (xw - e.x, y - e.y, d2 < e.r2, with
// the same doubles), so it flags a point in the box exactly when an entry of the list
// contains it; and every entry of its GrainGrid list that contains it is in the lane's list:
// the point's xw differs from its x by a whole multiple of W up to a rounding below 1e-12 of
// the box sizes (for coordinates within nb_bound), and nb_eps is far above that.
//
// Rebuilds lane l's list around its points, the box their bounding box widened by nb_margin
// (a narrower one, down to none, when more than kNeighbourCap images reach it). A point that
// is not finite is never inside a grain (every comparison with NaN or an infinite distance
// fails), so it needs no box. Lanes whose box cannot hold a list (every point not finite, or a
// coordinate beyond nb_bound) get an empty box: each of their points is resolved exactly. Lanes
// that even with no margin see more than kNeighbourCap images get a box and a list of one
// entry that flags every point in it. Slots past a lane's length hold an entry nothing is
// inside (r2 = -1), so a block of 8 lanes can test up to its longest list.
template <int L>
void rebuild_list(const BatchConstants& c, const BatchLanes& b, int l) {
    constexpr int cap = kNeighbourCap;
    double* __restrict box = b.scratch + kScratchBox * L;
    double* __restrict lx = b.scratch + kScratchList * L;
    double* __restrict ly = lx + cap * L;
    double* __restrict lr2 = ly + cap * L;
    int* __restrict count = b.iscratch + kScratchCount * L;
    const BatchMedium& md = *b.medium[l];
    double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
    for (int i = 0; i < c.np; ++i) {
        const double x = b.x[i * L + l], y = b.y[i * L + l];
        if (!(std::isfinite(x) && std::isfinite(y))) continue;
        x_lo = x < x_lo ? x : x_lo;
        x_hi = x > x_hi ? x : x_hi;
        y_lo = y < y_lo ? y : y_lo;
        y_hi = y > y_hi ? y : y_hi;
    }
    const double bound = md.nb_bound, eps = md.nb_eps, W = c.W;
    const bool boxed = x_lo <= x_hi && std::fabs(x_lo) <= bound && std::fabs(x_hi) <= bound &&
                       std::fabs(y_lo) <= bound && std::fabs(y_hi) <= bound;
    double X0 = INFINITY, X1 = -INFINITY, Y0 = INFINITY, Y1 = -INFINITY;
    int m = 0;
    if (boxed) {
        // Fills the slots for the box [X0, X1] x [Y0, Y1]; false when they overflow.
        auto collect = [&]() {
            m = 0;
            // The box in the frame: [a0, a1] and its copies one W to either side (periodic),
            // or all of x when it is a period wide.
            double a0 = X0, a1 = X1;
            bool all_x = false;
            if (c.periodic) {
                a0 = X0 - W * std::floor(X0 * c.inv_w);
                a1 = a0 + (X1 - X0);
                all_x = !(X1 - X0 < W);
            }
            const double y_min = Y0 - md.g_reach_max - eps, y_max = Y1 + md.g_reach_max + eps;
            int j = 0, hi = md.n_grains;  // first entry with g_y >= y_min
            while (j < hi) {
                const int mid = j + (hi - j) / 2;
                if (md.g_y[mid] < y_min) j = mid + 1;
                else hi = mid;
            }
            for (; j < md.n_grains && md.g_y[j] <= y_max; ++j) {
                const double gx = md.g_x[j], gy = md.g_y[j], rr = md.g_reach[j];
                const double qy = (gy < Y0 ? Y0 : gy > Y1 ? Y1 : gy) - gy;
                if (qy * qy > rr * rr) continue;
                bool near = all_x;
                for (int s = c.periodic ? -1 : 0; s <= (c.periodic ? 1 : 0) && !near; ++s) {
                    const double b0 = a0 + s * W, b1 = a1 + s * W;
                    const double qx = (gx < b0 ? b0 : gx > b1 ? b1 : gx) - gx;
                    near = qx * qx + qy * qy <= rr * rr;
                }
                if (!near) continue;
                if (m == cap) return false;
                lx[m * L + l] = gx;
                ly[m * L + l] = gy;
                lr2[m * L + l] = md.g_r2[j];
                ++m;
            }
            return true;
        };
        bool filled = false;
        for (double margin = md.nb_margin;; margin *= 0.25) {
            if (margin < 1e-3 * md.nb_margin) margin = 0.0;
            X0 = x_lo - margin;
            X1 = x_hi + margin;
            Y0 = y_lo - margin;
            Y1 = y_hi + margin;
            filled = collect();
            if (filled || margin == 0.0) break;
        }
        if (!filled) {  // too many images: every point in the box is resolved exactly
            X0 = x_lo - md.nb_margin;
            X1 = x_hi + md.nb_margin;
            Y0 = y_lo - md.nb_margin;
            Y1 = y_hi + md.nb_margin;
            lx[l] = 0.0;
            ly[l] = 0.0;
            lr2[l] = INFINITY;  // a point in the box is at a finite distance
            m = 1;
        }
    }
    for (int k = m; k < count[l]; ++k) {
        lx[k * L + l] = 0.0;
        ly[k * L + l] = 0.0;
        lr2[k * L + l] = -1.0;
    }
    count[l] = m;
    box[l] = X0;
    box[L + l] = X1;
    box[2 * L + l] = Y0;
    box[3 * L + l] = Y1;
}

// resolve_point (collisions.cpp) for one lane's point, scalar: the candidates [e, end) in
// list order, each tested at the position the previous ones left. The point's state is
// copied in and out so the touched store (a byte, which may alias anything) does not force it
// through memory between candidates.
struct LanePoint {
    double x, y, xw, vx, vy, px, py;
};

inline void resolve_lane(const double* __restrict ex, const double* __restrict ey,
                         const double* __restrict er, const double* __restrict er2,
                         const int* __restrict eg, int e, int end, double k_pen, LanePoint& q,
                         std::uint8_t* __restrict touched) {
    double x = q.x, y = q.y, xw = q.xw, vx = q.vx, vy = q.vy, px = q.px, py = q.py;
    for (; e != end; ++e) {
        const double dx = xw - ex[e], dy = y - ey[e];
        const double d2 = dx * dx + dy * dy;
        if (!(d2 < er2[e])) continue;
        const double dist = std::sqrt(d2);
        double nx = 0.0, ny = 1.0;  // a point exactly at the centre leaves upwards
        if (dist > 0.0) {
            nx = dx / dist;
            ny = dy / dist;
        }
        const double depth = er[e] - dist;
        px += k_pen * depth * nx;
        py += k_pen * depth * ny;
        x += depth * nx;
        xw += depth * nx;
        y += depth * ny;
        const double vn = vx * nx + vy * ny;
        if (vn < 0.0) {
            vx -= 2.0 * vn * nx;
            vy -= 2.0 * vn * ny;
        }
        touched[eg[e]] = 1;
    }
    q = {x, y, xw, vx, vy, px, py};
}

// GrainGrid::begin's cell for a point at (xw, y) in the frame, the same expressions, or -1
// where it names none (outside the grid's rows, or no grid).
inline int grid_cell(double xw, double y, double y_lo, double y_hi, double inv_cell_w, double inv_cell_h,
                     int nx, int ny) {
    const double fx = xw * inv_cell_w, fy = (y - y_lo) * inv_cell_h;
    const int cx = fx > 0.0 ? (fx < nx ? static_cast<int>(fx) : nx - 1) : 0;
    const int cy = fy > 0.0 ? (fy < ny ? static_cast<int>(fy) : ny - 1) : 0;
    return ((y >= y_lo) & (y < y_hi) & (nx != 0)) ? cy * nx + cx : -1;
}

// From how many flagged lanes of a point's row the collisions compute every lane's grid cell in
// one vector loop rather than each flagged lane's on its scalar path. Time per point-step against
// the scalar cells (BM_batch, one thread, 3 alternating rounds): AVX-512 (32 lanes) with 1, that
// is any flagged lane, 0.98 at 45 grains and 0.91 at 284 (with 4, in 2 rounds: 1.00 and 0.91);
// AVX2 with 4 1.01 and 0.96 (with 1, in 2 rounds: 1.02 and 0.95).
#ifdef __AVX512F__
constexpr int kCellsAtOnce = 1;
#else
constexpr int kCellsAtOnce = 4;
#endif

// Point rows whose prefilter runs before any of their flagged points is resolved (a ring of up to
// this many points: all of it). The scalar resolutions then run back to back, one lane's chain of
// square root and divisions beside the next one's, rather than each between two rows of vector
// loops. Time per point-step against resolving each row's points after its own prefilter
// (BM_batch, AVX-512, 32 lanes, one thread, 6 alternating rounds): 0.955-0.996 at 45 grains and
// 0.952-0.983 at 284; 8 rows (3 rounds) 0.98-0.99 and 0.98-1.00, 4 rows 1.00 and 1.01-1.03;
// AVX2 (2 rounds) 0.96 and 0.99.
constexpr int kRowsAtOnce = 32;

// The flagged points of rows [i0, i0 + rows) (hits: one lane mask per row), resolved one after
// another: independent of each other (a point's resolution reads and writes that point alone,
// and touched only gains ones), so the order across points does not matter; within a point it
// is the list's. A function of its own, not inlined: inside collisions() GCC kept the scalar
// chain's values in memory, beside the vector loops' constants.
template <int L, bool Mixed>
__attribute__((noinline)) void resolve_rows(const BatchConstants& c, const BatchLanes& b, const BatchMedium& one,
                                            int i0, int rows, const std::uint32_t* hits, std::uint32_t many,
                                            const double* xw_rows, const int* cell_rows) {
    const bool use_grid = c.use_grid;
    const double k_pen = c.k_pen, y_lo = c.y_lo, y_hi = c.y_hi;
    const double inv_cell_w = c.inv_cell_w, inv_cell_h = c.inv_cell_h;
    const int gnx = c.nx, gny = c.ny;
    std::uint8_t* __restrict touched = b.touched;
    const int* __restrict touched_row = b.touched_row;
    for (int r = 0; r < rows; ++r) {
        const int i = i0 + r;
        double* __restrict x = b.x + i * L;
        double* __restrict y = b.y + i * L;
        double* __restrict vx = b.vx + i * L;
        double* __restrict vy = b.vy + i * L;
        double* __restrict px = b.px + i * L;
        double* __restrict py = b.py + i * L;
        const double* __restrict xw = xw_rows + r * L;
        const int* __restrict cell = cell_rows + r * L;
        const bool cells = many >> r & 1u;
        std::uint32_t hit = hits[r];
        while (hit) {
            const int l = __builtin_ctz(hit);
            hit &= hit - 1;
            const double xl = x[l], yl = y[l], xwl = xw[l];
            const BatchMedium& md = Mixed ? *b.medium[l] : one;
            int e = 0, end = md.n_entries;  // brute force: every entry
            if (use_grid) {
                const int k = cells ? cell[l] : grid_cell(xwl, yl, y_lo, y_hi, inv_cell_w, inv_cell_h, gnx, gny);
                if (k < 0) continue;
                e = md.cell_start[k];
                end = md.cell_start[k + 1];
            }
            if (e == end) continue;
            LanePoint q{xl, yl, xwl, vx[l], vy[l], 0.0, 0.0};
            resolve_lane(md.ex, md.ey, md.er, md.er2, md.eg, e, end, k_pen, q, touched + touched_row[l]);
            x[l] = q.x;
            y[l] = q.y;
            vx[l] = q.vx;
            vy[l] = q.vy;
            px[l] = q.px;
            py[l] = q.py;
        }
    }
}

// Collisions (collisions.cpp). A point that starts outside every candidate stays where it is
// (nothing moves it between tests), so it needs no further work; only the lanes whose point starts
// inside some grain resolve their GrainGrid candidates in list order, scalar, exactly as
// resolve_point, after the prefilter of every row (resolve_rows). Which lanes those are is decided
// for all lanes at once, by the prefilter: a point outside its lane's box, or inside an entry of
// its lane's list, is flagged; every point resolve_point would move is (see rebuild_list), and a
// flagged point that is in no grain just resolves nothing. The lists are plain rows of
// [entry * L + lane], so the tests are vector loads and arithmetic, without gathers. A lane with a
// point outside its box gets a new list after the phase, from the points where they are then.
template <int L, bool Mixed>
void collisions(const BatchConstants& c, const BatchLanes& b) {
    // Mixed: the lanes' media may differ, each lane reads its own; otherwise all are lane 0's,
    // read once (a copy, so that its arrays stay in registers).
    const BatchMedium one = *b.medium[0];
    constexpr int G = 8;  // lanes per block sharing one list length
    const int n = c.np;
    const bool periodic = c.periodic, use_grid = c.use_grid;
    const double W = c.W, inv_w = c.inv_w, k_pen = c.k_pen;
    const double y_lo = c.y_lo, y_hi = c.y_hi;
    const int gnx = c.nx, gny = c.ny;
    const double inv_cell_w = c.inv_cell_w, inv_cell_h = c.inv_cell_h;
    const double* __restrict bx0 = b.scratch + kScratchBox * L;
    const double* __restrict bx1 = bx0 + L;
    const double* __restrict by0 = bx0 + 2 * L;
    const double* __restrict by1 = bx0 + 3 * L;
    const double* __restrict lx = b.scratch + kScratchList * L;
    const double* __restrict ly = lx + kNeighbourCap * L;
    const double* __restrict lr2 = ly + kNeighbourCap * L;
    double* __restrict flag = b.scratch + kScratchFlag * L;
    double* __restrict out = b.scratch + kScratchOut * L;
    int* __restrict group_k = b.iscratch + kScratchGroupK * L;
    const int* __restrict count = b.iscratch + kScratchCount * L;
    if (c.track_seen) {
        // The positions before collisions, whose cells pick the candidates, into the seen box
        // (a loop of its own: inside the point loop below it cost a third of the step).
        double* __restrict sx0 = b.seen_x0;
        double* __restrict sx1 = b.seen_x1;
        double* __restrict sy0 = b.seen_y0;
        double* __restrict sy1 = b.seen_y1;
        for (int i = 0; i < n; ++i) {
            const double* __restrict x = b.x + i * L;
            const double* __restrict y = b.y + i * L;
#pragma omp simd
            for (int l = 0; l < L; ++l) {
                const double xl = x[l], yl = y[l];
                sx0[l] = pick(xl < sx0[l], xl, sx0[l]);
                sx1[l] = pick(xl > sx1[l], xl, sx1[l]);
                sy0[l] = pick(yl < sy0[l], yl, sy0[l]);
                sy1[l] = pick(yl > sy1[l], yl, sy1[l]);
            }
        }
    }
    std::uint32_t rebuild = 0;  // one bit per lane, L <= 32
    constexpr int R = kRowsAtOnce;
    alignas(64) double xw_rows[R * L];  // x in the [0, W) frame
    alignas(64) int cell_rows[R * L];   // grid_cell per lane, where the row computed them
    std::uint32_t hits[R];
    for (int i0 = 0; i0 < n; i0 += R) {
        const int rows = n - i0 < R ? n - i0 : R;
        std::uint32_t many = 0;  // one bit per row: cell_rows holds its cells
        for (int r = 0; r < rows; ++r) {
            const int i = i0 + r;
            const double* __restrict x = b.x + i * L;
            const double* __restrict y = b.y + i * L;
            double* __restrict px = b.px + i * L;
            double* __restrict py = b.py + i * L;
            double* __restrict xw = xw_rows + r * L;
#pragma omp simd
            for (int l = 0; l < L; ++l) {
                const double xl = x[l], yl = y[l];
                xw[l] = periodic ? xl - W * std::floor(xl * inv_w) : xl;
                const bool in_box = (xl >= bx0[l]) & (xl <= bx1[l]) & (yl >= by0[l]) & (yl <= by1[l]);
                flag[l] = in_box ? 0.0 : 1.0;
                out[l] = in_box ? 0.0 : 1.0;
                px[l] = 0.0;
                py[l] = 0.0;
            }
            for (int g = 0; g < L / G; ++g) {
                const int kg = group_k[g];
                const double* __restrict xg = xw + g * G;
                const double* __restrict yg = y + g * G;
                double* __restrict fg = flag + g * G;
                for (int k = 0; k < kg; ++k) {
                    const double* __restrict qx = lx + k * L + g * G;
                    const double* __restrict qy = ly + k * L + g * G;
                    const double* __restrict qr2 = lr2 + k * L + g * G;
#pragma omp simd
                    for (int l = 0; l < G; ++l) {
                        const double dx = xg[l] - qx[l], dy = yg[l] - qy[l];
                        fg[l] = pick(dx * dx + dy * dy < qr2[l], 1.0, fg[l]);
                    }
                }
            }
            std::uint32_t hit = 0, left = 0;
#pragma omp simd reduction(| : hit, left)
            for (int l = 0; l < L; ++l) {
                hit |= (flag[l] != 0.0 ? 1u : 0u) << l;
                left |= (out[l] != 0.0 ? 1u : 0u) << l;
            }
            rebuild |= left;
            hits[r] = hit;
            // Enough flagged lanes (kCellsAtOnce): every lane's cell in one vector loop.
            if (use_grid && __builtin_popcount(hit) >= kCellsAtOnce) {
                many |= 1u << r;
                int* __restrict cell = cell_rows + r * L;
#pragma omp simd
                for (int l = 0; l < L; ++l)
                    cell[l] = grid_cell(xw[l], y[l], y_lo, y_hi, inv_cell_w, inv_cell_h, gnx, gny);
            }
        }
        resolve_rows<L, Mixed>(c, b, one, i0, rows, hits, many, xw_rows, cell_rows);
        if (!periodic) {
            for (int i = i0; i < i0 + rows; ++i) {
                double* __restrict x = b.x + i * L;
                double* __restrict vx = b.vx + i * L;
                double* __restrict px = b.px + i * L;
#pragma omp simd
                for (int l = 0; l < L; ++l) {
                    const double xl = x[l], p0 = px[l];
                    const bool left = xl < 0.0, right = (xl > W) & !left;
                    const double pl = p0 + k_pen * -xl, pr = p0 - k_pen * (xl - W);
                    px[l] = pick(left, pl, pick(right, pr, p0));
                    x[l] = pick(left, 0.0, pick(right, W, xl));
                    const double v = vx[l];
                    const bool flip = (left & (v < 0.0)) | (right & (v > 0.0));
                    vx[l] = pick(flip, -v, v);
                }
            }
        }
    }
    if (rebuild) {
        std::uint32_t groups = 0;
        while (rebuild) {
            const int l = __builtin_ctz(rebuild);
            rebuild &= rebuild - 1;
            rebuild_list<L>(c, b, l);
            groups |= 1u << (l / G);
        }
        for (int g = 0; g < L / G; ++g) {
            if (!(groups >> g & 1u)) continue;
            int k = 0;
            for (int l = g * G; l < (g + 1) * G; ++l) k = count[l] > k ? count[l] : k;
            group_k[g] = k;
        }
    }
}

// Forces (forces.cpp): gravity + penalty, springs (Eq. 2), area (Eq. 4), pressure (Eqs. 3-5).
// Leaves the area and the clamp flag per lane in scratch. compute_forces' first three loops
// (fx = gravity + penalty, the springs, the area) run as one loop over the springs, in the
// same order per point: a point's force starts from gravity + penalty where it is first
// touched (as spring i's first end for point 0, as spring i-1's second end for the others),
// then takes the springs' terms in spring order, and the area sums the same terms in the same
// order; the area depends on the positions alone, which forces() does not change. Point 0's
// start is written by spring 0 and read back by the last spring (First, Last below).
template <int L, bool First, bool Last>
void spring_row(const BatchConstants& c, const BatchLanes& b, int i, int j, double* __restrict area) {
    const double gx = c.gx, gy = c.gy, ks = c.ks, kd = c.kd;
    const double* __restrict xi = b.x + i * L;
    const double* __restrict yi = b.y + i * L;
    const double* __restrict xj = b.x + j * L;
    const double* __restrict yj = b.y + j * L;
    const double* __restrict vxi = b.vx + i * L;
    const double* __restrict vyi = b.vy + i * L;
    const double* __restrict vxj = b.vx + j * L;
    const double* __restrict vyj = b.vy + j * L;
    const double* __restrict pxi = b.px + i * L;
    const double* __restrict pyi = b.py + i * L;
    const double* __restrict pxj = b.px + j * L;
    const double* __restrict pyj = b.py + j * L;
    const double* __restrict d0 = b.d0 + i * L;
    double* __restrict fxi = b.fx + i * L;
    double* __restrict fyi = b.fy + i * L;
    double* __restrict fxj = b.fx + j * L;
    double* __restrict fyj = b.fy + j * L;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
        const double rx = xi[l] - xj[l], ry = yi[l] - yj[l];
        const double len = std::sqrt(rx * rx + ry * ry);
        const bool ok = len > 0.0;  // coincident points: no direction, no force
        const double ux = rx / len, uy = ry / len;
        const double vrel = (vxi[l] - vxj[l]) * ux + (vyi[l] - vyj[l]) * uy;
        const double f = -ks * (len - d0[l]) - kd * vrel;
        const double fxi0 = First ? gx + pxi[l] : fxi[l], fyi0 = First ? gy + pyi[l] : fyi[l];
        const double fxj0 = Last ? fxj[l] : gx + pxj[l], fyj0 = Last ? fyj[l] : gy + pyj[l];
        const double fxi1 = fxi0 + f * ux, fyi1 = fyi0 + f * uy;
        fxi[l] = pick(ok, fxi1, fxi0);
        fyi[l] = pick(ok, fyi1, fyi0);
        const double fxj1 = fxj0 - f * ux, fyj1 = fyj0 - f * uy;
        fxj[l] = pick(ok, fxj1, fxj0);
        fyj[l] = pick(ok, fyj1, fyj0);
        area[l] += 0.5 * (xi[l] + xj[l]) * (yj[l] - yi[l]);
    }
}

template <int L>
void forces(const BatchConstants& c, const BatchLanes& b) {
    const int n = c.np;  // at least 3 (SimParams::validate)
    const double nRT = c.nRT;
    const double floor_area = c.floor_area;
    double* __restrict area = b.scratch + kScratchArea * L;
    double* __restrict clamped = b.scratch + kScratchClamped * L;
    double* __restrict half_p = b.scratch + kScratchHalfP * L;
#pragma omp simd
    for (int l = 0; l < L; ++l) area[l] = 0.0;
    spring_row<L, true, false>(c, b, 0, 1, area);
    for (int i = 1; i + 1 < n; ++i) spring_row<L, false, false>(c, b, i, i + 1, area);
    spring_row<L, false, true>(c, b, n - 1, 0, area);
#pragma omp simd
    for (int l = 0; l < L; ++l) {
        const bool cl = area[l] < floor_area;
        const double v = cl ? floor_area : area[l];
        clamped[l] = cl ? 1.0 : 0.0;
        half_p[l] = 0.5 * nRT / v;
    }
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double* __restrict xi = b.x + i * L;
        const double* __restrict yi = b.y + i * L;
        const double* __restrict xj = b.x + j * L;
        const double* __restrict yj = b.y + j * L;
        double* __restrict fxi = b.fx + i * L;
        double* __restrict fyi = b.fy + i * L;
        double* __restrict fxj = b.fx + j * L;
        double* __restrict fyj = b.fy + j * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) {
            const double sx = half_p[l] * (yj[l] - yi[l]);
            const double sy = -half_p[l] * (xj[l] - xi[l]);
            fxi[l] += sx;
            fyi[l] += sy;
            fxj[l] += sx;
            fyj[l] += sy;
        }
    }
}

// Second half kick (integrator.cpp).
template <int L>
void kick(const BatchConstants& c, const BatchLanes& b) {
    const double h = c.h;
    const int m = c.np * L;
    double* __restrict vx = b.vx;
    double* __restrict vy = b.vy;
    const double* __restrict fx = b.fx;
    const double* __restrict fy = b.fy;
#pragma omp simd
    for (int k = 0; k < m; ++k) {
        vx[k] += h * fx[k];
        vy[k] += h * fy[k];
    }
}

// clipped_length (core/traversal.hpp) with its branches as selects; std::swap, std::max and
// std::min written out with their exact comparison semantics.
inline double clipped_length_select(double ax, double ay, double bx, double by, double H) {
    const double dx = bx - ax, dy = by - ay;
    const double len = std::sqrt(dx * dx + dy * dy);
    const bool a_in = (ay >= 0.0) & (ay <= H), b_in = (by >= 0.0) & (by <= H);
    const double u0 = (0.0 - ay) / dy, u1 = (H - ay) / dy;
    const bool swap = u0 > u1;
    double t0 = swap ? u1 : u0, t1 = swap ? u0 : u1;
    t0 = t0 < 0.0 ? 0.0 : t0;  // std::max(t0, 0.0)
    t1 = 1.0 < t1 ? 1.0 : t1;  // std::min(t1, 1.0)
    const double partial = len * (t1 - t0);
    const double cut = t1 > t0 ? partial : 0.0;
    return (a_in & b_in) ? len : (dy == 0.0 ? 0.0 : cut);
}

// simulate_droplet's measurements after a step, per lane; returns nonzero when a live lane's
// droplet stopped. A lane's updates happen only where the scalar loop would still reach them.
template <int L>
int measure(const BatchConstants& c, const BatchLanes& b) {
    const int n = c.np;
    double* __restrict comx = b.scratch + kScratchComX * L;
    double* __restrict comy = b.scratch + kScratchComY * L;
    const double* __restrict area = b.scratch + kScratchArea * L;
    const double* __restrict clamped = b.scratch + kScratchClamped * L;
#pragma omp simd
    for (int l = 0; l < L; ++l) {
        comx[l] = 0.0;
        comy[l] = 0.0;
    }
    for (int i = 0; i < n; ++i) {
        const double* __restrict x = b.x + i * L;
        const double* __restrict y = b.y + i * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) {
            comx[l] += x[l];
            comy[l] += y[l];
        }
    }
    const double np_d = c.np_d, dt = c.dt, H = c.H, blowup = c.blowup;
    const double stuck_drop = c.stuck_drop, stuck_window = c.stuck_window;
    const double sample_interval = c.sample_interval;
    const double* __restrict cap_at = b.cap;
    double* __restrict sx = b.sx;
    double* __restrict sy = b.sy;
    double* __restrict ref_y = b.ref_y;
    double* __restrict ref_t = b.ref_t;
    double* __restrict area_min = b.area_min;
    double* __restrict area_max = b.area_max;
    double* __restrict path = b.path;
    double* __restrict steps = b.steps;
    double* __restrict since_sample = b.since_sample;
    double* __restrict clamps = b.clamps;
    const double* __restrict live = b.live;
    double* __restrict stop = b.stop;
    int stopped = 0;
#pragma omp simd reduction(| : stopped)
    for (int l = 0; l < L; ++l) {
        const double s = steps[l] + 1.0;
        steps[l] = s;
        const double t = s * dt;
        clamps[l] += clamped[l];
        const double cx = comx[l] / np_d, cy = comy[l] / np_d;
        const double a = area[l];
        const bool bad = !(__builtin_isfinite(a) & __builtin_isfinite(cx) & __builtin_isfinite(cy));
        const bool blow = (a > blowup) & !bad;
        const bool failed = bad | blow;
        const bool inside = (cy >= 0.0) & (cy <= H) & !failed;
        const double amin = a < area_min[l] ? a : area_min[l];  // std::min(area_min, a)
        const double amax = area_max[l] < a ? a : area_max[l];  // std::max(area_max, a)
        area_min[l] = inside ? amin : area_min[l];
        area_max[l] = inside ? amax : area_max[l];
        // s % path_sample_interval == 0, counted instead of divided
        const double since = since_sample[l] + 1.0;
        const bool due = since == sample_interval;
        since_sample[l] = due ? 0.0 : since;
        const bool exited = (cy < 0.0) & !failed;
        const bool sample = (exited | due) & !failed;
        const double seg = clipped_length_select(sx[l], sy[l], cx, cy, H);
        const double path1 = path[l] + seg;
        path[l] = sample ? path1 : path[l];
        sx[l] = sample ? cx : sx[l];
        sy[l] = sample ? cy : sy[l];
        const bool going = !(failed | exited);
        const bool descended = cy < ref_y[l] - stuck_drop;
        const bool no_progress = going & (t - ref_t[l] > stuck_window) & !descended;
        ref_y[l] = (going & descended) ? cy : ref_y[l];
        ref_t[l] = (going & descended) ? t : ref_t[l];
        const bool cap = going & (s >= cap_at[l]) & !no_progress;
        const double code = bad           ? 1.0
                            : blow        ? 2.0
                            : exited      ? 3.0
                            : no_progress ? 4.0
                            : cap         ? 5.0
                                          : 0.0;
        const bool is_live = live[l] != 0.0;
        stop[l] = is_live ? code : 0.0;
        stopped |= (is_live & (code != 0.0)) ? 1 : 0;
    }
    return stopped;
}

template <int L>
long run(const BatchConstants& c, const BatchLanes& b) {
    static_assert(L % 8 == 0 && L <= 32, "8, 16 or 32 lanes: 64-byte rows, a 32-bit lane mask");
    bool mixed = false;
    for (int l = 1; l < L; ++l) mixed |= b.medium[l] != b.medium[0];
    for (long steps = 1;; ++steps) {
        kick_drift<L>(c, b);
        constraints<L>(c, b);
        if (mixed) collisions<L, true>(c, b);
        else collisions<L, false>(c, b);
        forces<L>(c, b);
        kick<L>(c, b);
        if (measure<L>(c, b) || steps == c.call_steps) return steps;
    }
}

inline BatchKernel kernel_for_lanes(int lanes) {
    switch (lanes) {
        case 8: return &run<8>;
        case 16: return &run<16>;
        case 32: return &run<32>;
        default: return nullptr;
    }
}
