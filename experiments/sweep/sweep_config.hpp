#pragma once
// A porosity sweep and the paper's figures as one config (droptort.sweep/1): T(phi) over
// media and droplets (Fig. 4, 7), droplet occupancy (Fig. 3), the area change (Fig. 5) and
// the sensitivity of T to the time step and the path-sampling interval, and paired variants
// (every medium again with other parameters, same media and starts: the convergence study).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sim_params.hpp"

namespace droptort {

inline constexpr const char* kSweepSchema = "droptort.sweep/1";

// The most droplets one sweep may simulate (porosities x media x droplets); every droplet's
// row is kept for the figures. The paper's sweep is 10 x 200 x 200 = 400 000.
inline constexpr double kMaxSweepDroplets = 1e7;

struct SweepConfig {
    std::vector<double> porosities = {0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
    int media = 10;             // media per porosity
    int droplets = 10;          // droplets per medium, each from a random start x
    double radius = 0.05;       // overlapping grains
    double radius_max = 0.0;
    std::uint64_t seed = 1;
    SimParams params;
    int averaging_chunk = 100;  // Fig. 7: points per bin
    // Fig. 3: occupancy of 'droplets' droplets in one overlapping medium (0 droplets: skip).
    struct Fig3 {
        double porosity = 0.7;
        int droplets = 100;
        std::uint64_t seed = 1;
    } fig3;
    // Fig. 5: S(t)/S0 through a non-overlapping medium (porosity 0: skip).
    struct Fig5 {
        double porosity = 0.79;
        double gap = 0.13;
        std::uint64_t seed = 1;
    } fig5;
    // Paired sensitivity at one porosity (media 0: skip).
    struct Sensitivity {
        double porosity = 0.7;
        int media = 5;
        int droplets = 20;
        std::vector<double> dt = {1e-5, 2e-5, 4e-5, 1e-4};
        std::vector<int> path_sample_interval = {1, 10, 100};
    } sensitivity;
    // Paired variants: each is simulated on every medium of the sweep from the same droplet
    // starts, so its T differs from the reference's only by its parameters; its params are
    // the config's params with the variant's fields changed. Variant 0 is the reference.
    struct Variant {
        std::string name;
        SimParams params;
    };
    std::vector<Variant> variants;
    int variant_count() const { return 1 + static_cast<int>(variants.size()); }
    const SimParams& params_of(int v) const { return v == 0 ? params : variants[static_cast<std::size_t>(v - 1)].params; }
    const std::string& name_of(int v) const;
};

inline constexpr const char* kReferenceVariant = "reference";

// 'where' is the config's file name: a params preset given as a file name ("params":
// "preset.json", also in a variant) is read relative to the config's folder.
SweepConfig sweep_config_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json sweep_config_to_json(const SweepConfig& c);

}  // namespace droptort
