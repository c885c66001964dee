#pragma once
// The objective a search (or a comparison run) maximises over, built from its config: droplet
// tortuosity over the full grain layout, restricted to the grains near the start layout's paths
// (SubspaceObjective), or over a generative encoding (EncodedObjective). Whatever the space,
// full_layout() maps its points back to the grain layout that best.json exports.
#include <cstdint>
#include <memory>
#include <vector>

#include "core/medium.hpp"
#include "core/sim_params.hpp"
#include "objectives/chain_encoding.hpp"
#include "objectives/subspace_objective.hpp"
#include "objectives/tortuosity_objective.hpp"

namespace droptort {

class SearchObjective {
public:
    // restrict_distance > 0: only grains within it of the start layout's paths move. An encoding
    // and a restriction exclude each other (InputError "encoding").
    SearchObjective(const Medium& start, const SimParams& params, const ObjectiveSettings& settings,
                    std::uint64_t seed, double restrict_distance = 0.0, const EncodingSettings& encoding = {});
    SearchObjective(const SearchObjective&) = delete;
    SearchObjective& operator=(const SearchObjective&) = delete;

    const Objective& objective() const;
    const TortuosityObjective& full() const { return full_; }
    // The grain layout of a point of objective().space().
    std::vector<double> full_layout(const std::vector<double>& x) const;

private:
    TortuosityObjective full_;
    std::unique_ptr<SubspaceObjective> sub_;
    std::unique_ptr<EncodedObjective> enc_;
};

}  // namespace droptort
