#pragma once
// An objective restricted to some grains: the others stay where the base layout has them.
// Fewer dimensions for any optimizer, e.g. only the grains near the droplet's path.
#include <memory>
#include <vector>

#include "core/medium.hpp"
#include "objectives/objective.hpp"

namespace droptort {

class SubspaceObjective final : public Objective {
public:
    // 'grains': the grain indices that stay free (ascending, unique).
    SubspaceObjective(const Objective& inner, std::vector<int> grains);

    Evaluation evaluate(std::span<const double> reduced) const override;
    const SearchSpace& space() const override { return space_; }
    std::string name() const override { return inner_.name(); }
    nlohmann::json settings() const override;
    double constraint(std::span<const double> reduced) const override;
    double min_gap() const override { return inner_.min_gap(); }
    std::vector<std::vector<PathPoint>> probe_paths(std::span<const double> reduced, int every) const override;

    std::vector<double> expand(std::span<const double> reduced) const;
    const std::vector<int>& grains() const { return grains_; }

private:
    const Objective& inner_;
    std::vector<int> grains_;
    std::vector<std::size_t> coords_;  // full-space coordinate of each reduced one
    SearchSpace space_;
};

// Grains whose surface comes within 'distance' of any point of the recorded paths.
std::vector<int> grains_near_paths(const Medium& m, const std::vector<std::vector<double>>& path_xy,
                                   double distance);

}  // namespace droptort
