#pragma once
// The interface between the batch driver (core/batch_simulation.cpp) and the batch kernel
// (core/batch_kernel.inl), which is compiled once per instruction set
// (core/batch_kernel_{sse2,avx2,avx512}.cpp) and chosen at run time.
//
// Only plain structs of numbers and raw pointers cross this boundary, on purpose: the kernel
// translation units are compiled with -mavx2 / -mavx512f, and any inline function they shared
// with the rest of the program (a std::vector member, an inline header function) could be
// emitted there with those instructions and picked by the linker for every caller. The kernel
// therefore includes nothing but this header and <cmath>.
#include <cstdint>

namespace droptort {

// Everything constant during one kernel call and shared by its lanes: parameters in the exact
// form the scalar kernel uses them, and the geometry of the media's grids. A block's lanes may
// hold droplets of different media with this geometry; what each reads of its own medium is
// its BatchMedium.
struct BatchConstants {
    int np = 0;               // points per ring
    int passes = 0;           // constraint passes
    double np_d = 0.0;        // np as a double: the centre of mass divides by it
    double dt = 0.0;
    double h = 0.0;           // 0.5 dt / point_mass, the half kick
    double inv_dt = 0.0;      // 1 / dt, the constraint's velocity correction
    double gx = 0.0, gy = 0.0;  // point_mass * gravity
    double ks = 0.0, kd = 0.0, nRT = 0.0;
    double floor_area = 0.0;  // area_clamp pi R0^2
    double k_pen = 0.0;
    double H = 0.0;           // medium height
    double blowup = 0.0;      // blowup_area pi R0^2
    double stuck_drop = 0.0, stuck_window = 0.0;
    double sample_interval = 1.0;  // path_sample_interval
    // > 0: return after at most this many steps (1: every step, for a compact path; the step
    // to a lane's next snapshot, for a recording). 0: only when a lane stops.
    long call_steps = 0;
    bool track_seen = false;       // keep BatchLanes' seen box (a recording needs it)

    // Broadphase. use_grid: a point's candidates are its cell's list (GrainGrid::begin);
    // otherwise every entry (Broadphase::brute_force).
    bool use_grid = true;
    bool periodic = true;
    double W = 1.0, inv_w = 1.0;
    double y_lo = 0.0, y_hi = 0.0, inv_cell_w = 0.0, inv_cell_h = 0.0;
    int nx = 0, ny = 0;
};

// One medium's broadphase, as a lane's droplet reads it: the grid's candidate lists as
// structure-of-arrays copies, and the contact prefilter's grains.
struct BatchMedium {
    const int* cell_start = nullptr;  // nx*ny + 1 offsets (grid) or null (brute force)
    int n_entries = 0;                // grid entries, or every entry for brute force
    const double* ex = nullptr;       // entry centre, radius, radius squared, grain index
    const double* ey = nullptr;
    const double* er = nullptr;
    const double* er2 = nullptr;
    const int* eg = nullptr;

    // Contact prefilter (see rebuild_list() and collisions() in core/batch_kernel.inl): per
    // lane, the broadphase entries near the droplet, found among every entry (GrainGrid::all)
    // sorted by y: centre, radius squared (the same doubles as the grid's entries) and reach
    // r + 2 nb_eps (which entries go in a list; nb_eps is far above the rounding of a point's
    // frame coordinate). nb_margin: how far a point may move before its lane's list is
    // rebuilt; nb_bound: lanes with a coordinate beyond it resolve every point exactly.
    int n_grains = 0;
    const double* g_x = nullptr;
    const double* g_y = nullptr;  // ascending
    const double* g_reach = nullptr;
    const double* g_r2 = nullptr;
    double g_reach_max = 0.0;
    double nb_margin = 0.0, nb_bound = 0.0, nb_eps = 0.0;
};

// The state of a block of 'lanes' droplets. Point arrays are indexed [point * lanes + lane]
// (lane-minor, so a loop over lanes is contiguous); per-lane arrays [lane]. Every array is
// 64-byte aligned and lanes is a multiple of 8.
struct BatchLanes {
    int lanes = 0;
    double *x, *y, *vx, *vy, *fx, *fy, *px, *py;  // as Droplet
    double *d0, *half_lmax, *lmax2;               // per lane too: d0 depends on the start's bits
    // Measurements, as simulate_droplet's locals: last path sample, stuck reference, area
    // range inside the medium, path length, steps (as a double), steps since the last
    // path sample, pressure clamps (as a double).
    double *sx, *sy, *ref_y, *ref_t, *area_min, *area_max, *path, *steps, *since_sample, *clamps;
    // The box of every position a point had when its collisions were resolved (the positions
    // whose grid cells picked its candidates), since the driver last reset it: what a
    // recording keeps to tell which grains a droplet could have met (core/droplet_recording.hpp).
    double *seen_x0, *seen_x1, *seen_y0, *seen_y1;
    double* live;  // 1: the lane carries a droplet; 0: idle filler whose results are ignored
    double* stop;  // out: the Stop code of a live lane's droplet, 0 while it runs
    // Per lane: its droplet's medium, and the step count at which the droplet stops on the
    // time cap (lround(max_time / dt) as a double, or earlier where its group needs no more).
    const BatchMedium* const* medium;
    const double* cap;
    std::uint8_t* touched;     // touched[touched_row[lane] + grain] = 1 for every grain hit
    const int* touched_row;
    double* scratch;  // kBatchScratchDoubles * lanes doubles for the kernel
    int* iscratch;    // kBatchScratchInts * lanes ints for the kernel
};

// Scratch layout. Doubles, in rows of 'lanes': the kernel's per-lane temporaries (the rows
// below), then per lane its prefilter box (x0, x1, y0, y1) and list: entry k's x, y and r2 in
// rows kScratchList + k, + kNeighbourCap + k, + 2 kNeighbourCap + k. Ints, in rows of 'lanes':
// per lane its list length, and per block of 8 lanes the longest of theirs.
// The driver empties every list (init_neighbour_lists in core/batch_simulation.cpp) before a
// block's first step.
inline constexpr int kNeighbourCap = 32;
inline constexpr int kScratchArea = 0;     // forces: the enclosed area, read by the measurements
inline constexpr int kScratchClamped = 1;  // ... whether the pressure's area was clamped
inline constexpr int kScratchHalfP = 2;    // ... half the pressure
inline constexpr int kScratchComX = 3;     // measurements: the centre of mass
inline constexpr int kScratchComY = 4;
inline constexpr int kScratchFlag = 5;     // collisions: the prefilter's flag of a row
inline constexpr int kScratchOut = 6;      // ... the row's points outside their box
inline constexpr int kScratchBox = 7;
inline constexpr int kScratchList = 11;
inline constexpr int kBatchScratchDoubles = kScratchList + 3 * kNeighbourCap;
inline constexpr int kScratchCount = 0;
inline constexpr int kScratchGroupK = 1;
inline constexpr int kBatchScratchInts = 2;

// Advances every lane by whole steps until at least one live lane's droplet stops (its code
// in stop[lane]), or by call_steps steps; returns the number of steps taken. Needs at least one live lane.
using BatchKernel = long (*)(const BatchConstants&, const BatchLanes&);

// The kernel for 8, 16 or 32 lanes compiled for each instruction set (null for other widths).
// Call one only if simd_isa_supported() says the CPU has its instruction set.
BatchKernel batch_kernel_sse2(int lanes);
BatchKernel batch_kernel_avx2(int lanes);
BatchKernel batch_kernel_avx512(int lanes);

}  // namespace droptort
