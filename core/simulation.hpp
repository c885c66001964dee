#pragma once
/// \file
/// The simulation loop composing the kernels, and the many-droplets entry point that sweeps,
/// objectives and the CLI call.
#include <cstdint>
#include <span>
#include <vector>

#include "core/collisions.hpp"
#include "core/droplet_recording.hpp"
#include "core/droplet_result.hpp"
#include "core/grain_grid.hpp"
#include "core/medium.hpp"
#include "core/sim_params.hpp"
#include "core/simd_isa.hpp"

namespace droptort {

/// How simulate_droplet and simulate_droplets run and what they record.
struct SimOptions {
    bool record_path = false;     ///< keep the sampled centre-of-mass path and the final ring
    /// \> 0: keep a compact path instead (what path-guided searches read): the last path sample
    /// every path_every steps, plus the start and the end. Runs on the batch kernel too, with
    /// the scalar kernel's bits. Ignored when record_path is set.
    int path_every = 0;
    int record_area_every = 0;    ///< \> 0: keep (t, y_com, S) every this many steps
    bool measure_area_ratio = false;  ///< compute S0 so area_min/max can be reported as S/S0
    double reference_area = 0.0;  ///< S0 if already known (0: compute when needed)
    Broadphase broadphase = Broadphase::grid;
    double start_y = 0.0;         ///< 0: the default start height, start_height()
    double record_after_exit = 0.0;  ///< keep recording the area this long after the exit (Fig. 5)
    /// simulate_droplets runs the batch kernel (core/batch_simulation.cpp): this many droplets
    /// side by side in SIMD lanes, 8, 16 or 32 (0: default_lanes(simd), and the scalar kernel
    /// for fewer than kBatchMinStarts starts). Results do not depend on either setting: every
    /// lane computes the scalar kernel's bits.
    int lanes = 0;
    SimdIsa simd = SimdIsa::automatic;  ///< the batch kernel's instruction set (tests force others)
};

/// Default start: centre at H + r_max + 1.6 R0, above every grain (docs/model.md\#measurements).
double start_height(const Medium& m, const SimParams& p);

/// The free-fall equilibrium ring. Uniform gravity does not deform the ring, so this relaxes
/// it without gravity for 0.05 time units and averages the last 0.01.
struct EquilibriumRing {
    double area;     ///< S0, the reference of the area ratio S/S0
    double tension;  ///< mean spring tension (mean_spring_tension), the Bond number's sigma
};
EquilibriumRing equilibrium_ring(const SimParams& p);
inline double equilibrium_area(const SimParams& p) { return equilibrium_ring(p).area; }

/// One droplet from x0 at rest. Allocates only at the start (and for recordings).
DropletResult simulate_droplet(const Medium& m, const GrainGrid& grid, const SimParams& p, double x0,
                               const SimOptions& opt = {});

/// With lanes = 0, fewer starts than this run on the scalar kernel, which is faster for them.
inline constexpr std::size_t kBatchMinStarts = 4;

/// Many droplets in one medium, in parallel (TBB), results in the order of x0s. Each result
/// depends only on its own start and equals simulate_droplet's bit for bit, for any thread
/// count, lane width or instruction set. Runs the batch kernel (also for a compact path,
/// path_every); with recordings (record_path, record_area_every), or fewer than kBatchMinStarts starts and lanes = 0, every droplet runs
/// simulate_droplet instead. Throws InputError for bad
/// parameters, lanes not in {0, 8, 16, 32} or a simd the CPU does not support.
std::vector<DropletResult> simulate_droplets(const Medium& m, const SimParams& p,
                                             std::span<const double> x0s,
                                             const SimOptions& opt = {});

/// When the rest of a group's droplets are not needed (simulate_droplet_groups): once the
/// droplets that ended make the group's outcome certain for the caller, e.g. an objective for
/// which that many stuck starts, or one failed start, make a layout infeasible.
struct DropletGroupStop {
    int stuck = 0;        ///< \> 0: decided once this many of its droplets ended stuck
    bool failed = false;  ///< decided once one of its droplets failed
};

/// One medium's droplets in a pooled run.
struct DropletGroup {
    const Medium* medium = nullptr;  ///< not owned; must outlive the call
    std::span<const double> x0s;     ///< the starts
    DropletGroupStop stop;           ///< none by default: every droplet runs to its end
    /// Droplets recorded in another medium (core/droplet_recording.hpp), not owned: a start
    /// recorded there (the same x0, bit for bit) resumes from its last snapshot before it could
    /// have met a grain that differs, or takes the recorded result. Used only where the
    /// recording is compatible (the same parameters, options, grid geometry, grain count and
    /// start); every result is the same as without it.
    const MediumRecording* resume = nullptr;
    /// Not owned: if set, this group's droplets are recorded into it, a snapshot every
    /// record_every steps (the batch kernel only: groups that run on the scalar kernel record
    /// nothing).
    MediumRecording* record = nullptr;
    int record_every = 128;
};

/// What a pooled run did with one group.
struct DropletGroupResult {
    /// Per start, in order: simulate_droplet's result bit for bit where ended[k] is 1; where
    /// it is 0 only x0 is set.
    std::vector<DropletResult> drops;
    std::vector<std::uint8_t> ended;  ///< per start: 1 when drops[k] is its droplet's result
    /// -1: every droplet ran to its end (ended is all 1). Otherwise the group's stop rule held
    /// at this step: the first step s (each droplet counting its own steps) such that the
    /// droplets that ended within s steps meet the rule. Exactly those droplets have ended[k]
    /// = 1; every other one was still running at step s (or ended later). The step and that
    /// set depend only on the droplets, never on threads or scheduling: every droplet runs
    /// until it ends or reaches the step.
    long decided_at = -1;
    /// Per start: the steps it did not simulate, taken from DropletGroup::resume (its whole
    /// run where the recorded result stood); 0 where it started afresh or did not run.
    std::vector<long> resumed;
};

/// What a pooled run did, added to by each call (the bench and the tests read it).
struct DropletPoolStats {
    long splits = 0;         ///< blocks that handed half their droplets to an idle thread
    long droplets_cut = 0;   ///< droplets dropped at their group's decision
    long lane_steps = 0;     ///< steps times lanes the batch kernel ran, idle lanes included
    long droplet_steps = 0;  ///< steps of live droplets among them
    long resumed_steps = 0;  ///< steps not simulated: droplets resumed from a recording
    long groups_shared = 0;  ///< groups whose droplets shared blocks with other groups'
};

/// Many groups of droplets (one medium and its starts each) pooled over every thread: each
/// group's blocks of lanes refill from the group's starts, blocks of every group run side by
/// side, and a thread that runs out of work takes half of the droplets of a block still
/// running, so that a batch ends when its work does rather than with its slowest group.
/// Groups with fewer droplets to run than a block has lanes share blocks with other such
/// groups whose media have the same domain, grid geometry and grain count (a racing round, a
/// resumed group): a block's lanes then hold droplets of several media.
/// Every result that ends equals simulate_droplets' bit for bit (a droplet's bits do not
/// depend on its lane, block, neighbours or thread), and so do the compact paths
/// (SimOptions::path_every). A group with a stop rule drops the droplets it no longer needs
/// (DropletGroupResult::decided_at). 'stats', if given, is added to. Throws InputError as
/// simulate_droplets.
std::vector<DropletGroupResult> simulate_droplet_groups(std::span<const DropletGroup> groups, const SimParams& p,
                                                        const SimOptions& opt = {}, DropletPoolStats* stats = nullptr);

}  // namespace droptort
