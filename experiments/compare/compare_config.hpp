#pragma once
// A comparison of optimizers as one config (droptort.compare/1): a grid of optimizers (any
// registry name with its settings) x objectives x media instances x seeds, every run under
// the same evaluation budget, every best layout judged on held-out starts (COCO/BBOB,
// IOHprofiler, Nevergrad: cost counted in evaluations).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/media_generators.hpp"
#include "core/sim_params.hpp"
#include "objectives/chain_encoding.hpp"
#include "objectives/robustness.hpp"
#include "objectives/tortuosity_objective.hpp"

namespace droptort {

inline constexpr const char* kCompareSchema = "droptort.compare/1";

struct CompareOptimizer {
    std::string name;   // registry name (droptort optimizers)
    std::string label;  // unique display label (default: the name)
    nlohmann::json settings = nlohmann::json::object();
    EncodingSettings encoding;  // "chains": the run searches the chain encoding's parameters
};

struct CompareObjective {
    std::string label;  // unique (default: the kind)
    ObjectiveSettings settings;
    std::vector<double>
        targets;  // objective values for ERT / ECDF; empty: derived (deciles of the final bests)
};

struct CompareConfig {
    std::vector<CompareOptimizer> optimizers;
    std::vector<CompareObjective> objectives;
    // Media instances ("instances": {"count", porosity, radius, ..., "seed"}): instance i is
    // generated from 'medium' with seed medium.seed + i (instance 0 with the defaults is the
    // embedded default medium).
    int instances = 3;
    MediumSpec medium;
    std::vector<std::uint64_t>
        seeds;  // one run per seed; a count n in the file means seed, ..., seed + n - 1
    long evaluations = 500;
    std::string reference;  // the label the tests compare against (default: first local-search)
    RobustnessSettings held_out;
    double headline_epsilon =
        1e-3;  // the held-out level that judges a run (must be in held_out.epsilons)
    SimParams params;

    long runs() const {
        return static_cast<long>(optimizers.size() * objectives.size() * seeds.size()) * instances;
    }
};

// Parses strictly: unknown keys and bad values name their path; optimizer names and
// settings are checked by the registry. Missing lists get the defaults (local search K = 1,
// random search; the single and robust objectives; 10 seeds).
CompareConfig compare_config_from_json(const nlohmann::json& j, const std::string& where);
// The resolved config (every default filled in, seeds listed), as saved beside the results.
nlohmann::json compare_config_to_json(const CompareConfig& c);

}  // namespace droptort
