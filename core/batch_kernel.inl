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
// - collisions per point and lane in candidate order, by a scalar copy of resolve_point.
// Conditions combine with & and | rather than && and ||: the same truth values without the
// short-circuit branches that would keep GCC from vectorizing a loop.
// Intermediate values computed for lanes that the scalar code would not compute (a sqrt of
// zero, a division by zero) are never selected.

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

// GrainGrid::begin's cell coordinate: static_cast<int>(q) clamped to [0, n). The scalar code
// converts out-of-range values too (x86 gives INT_MIN, clamped to 0); here the conversion only
// sees values it can represent, with the same result: q outside [0, 2^31) or NaN gives cell 0.
inline int cell_coordinate(double q, int n) {
    const double qc = ((q >= 0.0) & (q < 2147483648.0)) ? q : 0.0;
    const int c = static_cast<int>(qc);
    return c >= n ? n - 1 : c;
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

// Collisions (collisions.cpp). A point that starts outside every candidate stays where it is
// (nothing moves it between tests), so it needs no further work; only the lanes whose point
// starts inside some grain resolve their GrainGrid candidates in list order, scalar, exactly
// as resolve_point. Which lanes those are is decided for all lanes at once. In grid mode the
// test runs against the prefilter's fine cell (a few entries, often none) instead of the
// GrainGrid list: any entry the point is inside reaches the point's fine cell, so the fine list
// contains it, and a lane the prefilter flags without a real contact just resolves nothing.
// Contacts are a minority of point-steps, and a contact touches few lanes at a time.
template <int L>
void collisions(const BatchConstants& c, const BatchLanes& b) {
    const int n = c.np;
    const bool periodic = c.periodic, use_grid = c.use_grid;
    const double W = c.W, inv_w = c.inv_w, k_pen = c.k_pen;
    const double y_lo = c.y_lo, y_hi = c.y_hi;
    const int n_entries = c.n_entries;
    const int fnx = c.fnx, fny = c.fny;
    const double f_inv_w = c.f_inv_w, f_inv_h = c.f_inv_h;
    const double fnx_d = fnx, fny_d = fny;
    const std::int64_t* __restrict f_list = c.f_list;
    const int gnx = c.nx, gny = c.ny;
    const double inv_cell_w = c.inv_cell_w, inv_cell_h = c.inv_cell_h;
    const double* __restrict f_x = c.f_x;
    const double* __restrict f_y = c.f_y;
    const double* __restrict f_r2 = c.f_r2;
    const double* __restrict ex = c.ex;
    const double* __restrict ey = c.ey;
    const double* __restrict er = c.er;
    const double* __restrict er2 = c.er2;
    const int* __restrict eg = c.eg;
    const int* __restrict cell_start = c.cell_start;
    double* __restrict xw = b.scratch;  // x in the [0, W) frame
    int* __restrict first = b.iscratch;
    int* __restrict count = b.iscratch + L;
    int* __restrict inside = b.iscratch + 2 * L;
    int* __restrict coarse = b.iscratch + 3 * L;  // GrainGrid cell
    std::uint8_t* __restrict touched = b.touched;
    const int* __restrict touched_row = b.touched_row;
    for (int i = 0; i < n; ++i) {
        double* __restrict x = b.x + i * L;
        double* __restrict y = b.y + i * L;
        double* __restrict vx = b.vx + i * L;
        double* __restrict vy = b.vy + i * L;
        double* __restrict px = b.px + i * L;
        double* __restrict py = b.py + i * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) {
            xw[l] = periodic ? x[l] - W * std::floor(x[l] * inv_w) : x[l];
            px[l] = 0.0;
            py[l] = 0.0;
            inside[l] = 0;
        }
        int kmax = 0;
        if (!use_grid) {
            kmax = n_entries;
            for (int k = 0; k < kmax; ++k) {
                const double exk = ex[k], eyk = ey[k], er2k = er2[k];  // every lane tests entry k
#pragma omp simd
                for (int l = 0; l < L; ++l) {
                    const double dx = xw[l] - exk, dy = y[l] - eyk;
                    inside[l] |= (dx * dx + dy * dy < er2k) ? 1 : 0;
                }
            }
        } else if (fnx > 0) {
#pragma omp simd reduction(max : kmax)
            for (int l = 0; l < L; ++l) {
                const bool band = (y[l] >= y_lo) & (y[l] < y_hi);  // else GrainGrid::begin is empty
                const double qx = xw[l] * f_inv_w, qy = (y[l] - y_lo) * f_inv_h;
                const bool covered = (qx >= 0.0) & (qx < fnx_d) & (qy >= 0.0) & (qy < fny_d);
                const int cell = cell_coordinate(qy, fny) * fnx + cell_coordinate(qx, fnx);
                const std::int64_t list = f_list[cell];
                const int k = (band & covered) ? static_cast<int>(list >> 32) : 0;
                first[l] = static_cast<int>(list & 0xffffffff);
                count[l] = k;
                coarse[l] = cell_coordinate((y[l] - y_lo) * inv_cell_h, gny) * gnx +
                            cell_coordinate(xw[l] * inv_cell_w, gnx);
                inside[l] = (band & !covered) ? 1 : 0;  // outside the prefilter: resolve exactly
                kmax = k > kmax ? k : kmax;
            }
            for (int k = 0; k < kmax; ++k) {
#pragma omp simd
                for (int l = 0; l < L; ++l) {
                    const bool valid = k < count[l];
                    const int e = valid ? first[l] + k : 0;
                    const double dx = xw[l] - f_x[e], dy = y[l] - f_y[e];
                    inside[l] |= (valid & (dx * dx + dy * dy < f_r2[e])) ? 1 : 0;
                }
            }
        }
        std::uint32_t lanes_inside = 0;  // one bit per lane, L <= 32
        for (int l = 0; l < L; ++l) lanes_inside |= static_cast<std::uint32_t>(inside[l]) << l;
        while (lanes_inside) {
            const int l = __builtin_ctz(lanes_inside);
            lanes_inside &= lanes_inside - 1;
            int e = 0, end = n_entries;  // brute force: every entry
            if (use_grid) {
                // GrainGrid::begin of a point in the band
                e = cell_start[coarse[l]];
                end = cell_start[coarse[l] + 1];
            }
            LanePoint q{x[l], y[l], xw[l], vx[l], vy[l], px[l], py[l]};
            resolve_lane(ex, ey, er, er2, eg, e, end, k_pen, q, touched + touched_row[l]);
            x[l] = q.x;
            y[l] = q.y;
            vx[l] = q.vx;
            vy[l] = q.vy;
            px[l] = q.px;
            py[l] = q.py;
        }
        if (!periodic) {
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

// Forces (forces.cpp): gravity + penalty, springs (Eq. 2), area (Eq. 4), pressure (Eqs. 3-5),
// each loop in the scalar loop's order. Leaves the area and the clamp flag per lane in scratch.
template <int L>
void forces(const BatchConstants& c, const BatchLanes& b) {
    const int n = c.np, m = n * L;
    const double gx = c.gx, gy = c.gy, ks = c.ks, kd = c.kd, nRT = c.nRT;
    const double floor_area = c.floor_area;
    double* __restrict area = b.scratch + 1 * L;
    double* __restrict clamped = b.scratch + 2 * L;
    double* __restrict half_p = b.scratch + 3 * L;
    {
        double* __restrict fx = b.fx;
        double* __restrict fy = b.fy;
        const double* __restrict px = b.px;
        const double* __restrict py = b.py;
#pragma omp simd
        for (int k = 0; k < m; ++k) {
            fx[k] = gx + px[k];
            fy[k] = gy + py[k];
        }
    }
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double* __restrict xi = b.x + i * L;
        const double* __restrict yi = b.y + i * L;
        const double* __restrict xj = b.x + j * L;
        const double* __restrict yj = b.y + j * L;
        const double* __restrict vxi = b.vx + i * L;
        const double* __restrict vyi = b.vy + i * L;
        const double* __restrict vxj = b.vx + j * L;
        const double* __restrict vyj = b.vy + j * L;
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
            const double fxi0 = fxi[l], fyi0 = fyi[l], fxj0 = fxj[l], fyj0 = fyj[l];
            const double fxi1 = fxi0 + f * ux, fyi1 = fyi0 + f * uy;
            fxi[l] = pick(ok, fxi1, fxi0);
            fyi[l] = pick(ok, fyi1, fyi0);
            const double fxj1 = fxj0 - f * ux, fyj1 = fyj0 - f * uy;
            fxj[l] = pick(ok, fxj1, fxj0);
            fyj[l] = pick(ok, fyj1, fyj0);
        }
    }
#pragma omp simd
    for (int l = 0; l < L; ++l) area[l] = 0.0;
    for (int i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double* __restrict xi = b.x + i * L;
        const double* __restrict yi = b.y + i * L;
        const double* __restrict xj = b.x + j * L;
        const double* __restrict yj = b.y + j * L;
#pragma omp simd
        for (int l = 0; l < L; ++l) area[l] += 0.5 * (xi[l] + xj[l]) * (yj[l] - yi[l]);
    }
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
    double* __restrict comx = b.scratch + 4 * L;
    double* __restrict comy = b.scratch + 5 * L;
    const double* __restrict area = b.scratch + 1 * L;
    const double* __restrict clamped = b.scratch + 2 * L;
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
    const double max_steps = c.max_steps, sample_interval = c.sample_interval;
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
        const bool cap = going & (s >= max_steps) & !no_progress;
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
    for (long steps = 1;; ++steps) {
        kick_drift<L>(c, b);
        constraints<L>(c, b);
        collisions<L>(c, b);
        forces<L>(c, b);
        kick<L>(c, b);
        if (measure<L>(c, b) || c.single_step) return steps;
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
