#pragma once
// The batch kernel behind simulate_droplets: blocks of droplets in SIMD lanes, in parallel.
#include <span>
#include <vector>

#include "core/droplet_result.hpp"
#include "core/grain_grid.hpp"
#include "core/medium.hpp"
#include "core/sim_params.hpp"
#include "core/simulation.hpp"

namespace droptort {

// Throws InputError for lanes not in {0, 8, 16, 32} or a simd the CPU does not support.
void validate_batch_options(const SimOptions& opt);

// simulate_droplet for every start, bit for bit, without recordings (opt.record_path and
// opt.record_area_every are ignored). p must be valid; opt.lanes and opt.simd are checked.
std::vector<DropletResult> simulate_droplets_batch(const Medium& m, const GrainGrid& grid,
                                                   const SimParams& p, std::span<const double> x0s,
                                                   const SimOptions& opt);

}  // namespace droptort
