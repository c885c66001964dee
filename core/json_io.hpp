#pragma once
// JSON documents of docs/formats.md: droptort.medium/1, SimParams, droptort.result/1.
// Doubles are written in their shortest exact form and read back bit for bit.
#include <nlohmann/json.hpp>

#include "core/droplet_result.hpp"
#include "core/medium.hpp"
#include "core/sim_params.hpp"

namespace droptort {

inline constexpr const char* kMediumSchema = "droptort.medium/1";
inline constexpr const char* kResultSchema = "droptort.result/1";
inline constexpr const char* kParamsSchema = "droptort.params/1";

nlohmann::json medium_to_json(const Medium& m);
// Needs schema, domain, grains (and overlapping); porosity is recomputed, generator optional.
// Validates the medium; throws InputError with the field's path.
Medium medium_from_json(const nlohmann::json& j, const std::string& path = "");

nlohmann::json params_to_json(const SimParams& p);
// Fields absent from j keep their value in 'base'; the result is validated.
SimParams params_from_json(const nlohmann::json& j, const SimParams& base = {},
                           const std::string& path = "");

nlohmann::json result_to_json(const DropletResult& r, double porosity, const SimParams& p);

}  // namespace droptort
