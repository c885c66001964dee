#pragma once
// droptort.best/1: the best layout a search found, with everything needed to replay it.
#include <string>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "core/sim_params.hpp"
#include "objectives/tortuosity_objective.hpp"

namespace droptort {

inline constexpr const char* kBestSchema = "droptort.best/1";

// What a best.json holds beyond the free-form report fields.
struct BestFile {
    Medium medium;
    SimParams params;
    ObjectiveSettings objective;
    double value = 0.0;       // the objective's value of the layout
    double tortuosity = 0.0;  // T of the one droplet started at the middle
};

// Reads the parts of a best.json a replay needs; throws InputError naming the field.
BestFile read_best_file(const nlohmann::json& j, const std::string& where);

}  // namespace droptort
