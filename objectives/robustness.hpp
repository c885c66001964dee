#pragma once
// Held-out robustness of a layout (DESIGN §4): T over N fresh starts x0 + ε u (offsets never
// seen by a search) at several ε. This, not an objective's own value, judges a layout.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/medium.hpp"
#include "core/sim_params.hpp"

namespace droptort {

struct RobustnessLevel {
    double epsilon = 0.0;
    int starts = 0;
    double mean = 0.0;          // stuck and failed starts counted as T = 0
    double mean_exited = 0.0;   // over the starts that exited
    double median = 0.0;        // over the starts that exited
    double min = 0.0;           // over the starts that exited
    double stuck_fraction = 0.0;
    int failed = 0;
};

struct RobustnessSettings {
    int starts = 50;
    std::vector<double> epsilons = {1e-9, 1e-6, 1e-3};
    void validate() const;
};

// Offsets come from a stream of 'seed' reserved for held-out starts, so they differ from
// every objective's offsets.
std::vector<RobustnessLevel> held_out_robustness(const Medium& m, const SimParams& p,
                                                 const RobustnessSettings& s, std::uint64_t seed);

nlohmann::json robustness_to_json(const std::vector<RobustnessLevel>& levels);
// Its inverse, strict: InputError naming the field under 'path' for anything else.
std::vector<RobustnessLevel> robustness_from_json(const nlohmann::json& j, const std::string& path);

}  // namespace droptort
