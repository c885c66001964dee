#pragma once
// A quality-diversity search's archive as files: archive.json (droptort.archive/1: the
// descriptor axes and every elite with its cell, descriptors, value, the evaluation that found
// it, its decoded layout as a medium and the T of one droplet from the middle top) and
// archive.png, a grid of the elites' pictures in cell order, the best one framed.
#include <filesystem>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "core/sim_params.hpp"

namespace droptort {

inline constexpr const char* kArchiveSchema = "droptort.archive/1";

// 'archive' as Optimizer::archive() gives it; 'full_layout' maps an elite's layout (in the
// objective's coordinates) to the grain layout of 'start'. Both files are written atomically.
void write_archive(const std::filesystem::path& out, const nlohmann::json& archive, const Medium& start,
                   const SimParams& params, const std::function<std::vector<double>(const std::vector<double>&)>& full_layout);

}  // namespace droptort
