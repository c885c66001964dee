#include "objectives/subspace_objective.hpp"

#include <cmath>

#include "core/medium.hpp"

namespace droptort {

SubspaceObjective::SubspaceObjective(const Objective& inner, std::vector<int> grains)
    : inner_(inner), grains_(std::move(grains)) {
    const SearchSpace& full = inner_.space();
    for (std::size_t c = 0; c < full.size(); ++c) {
        for (int g : grains_) {
            if (full.grain[c] == g) {
                coords_.push_back(c);
                space_.lower.push_back(full.lower[c]);
                space_.upper.push_back(full.upper[c]);
                space_.start.push_back(full.start[c]);
                space_.periodic.push_back(full.periodic[c]);
                space_.grain.push_back(g);
                space_.axis.push_back(full.axis[c]);
                space_.radius.push_back(full.radius[c]);
                break;
            }
        }
    }
}

std::vector<double> SubspaceObjective::expand(std::span<const double> reduced) const {
    std::vector<double> x = inner_.space().start;
    for (std::size_t i = 0; i < coords_.size(); ++i) x[coords_[i]] = reduced[i];
    return x;
}

Evaluation SubspaceObjective::evaluate(std::span<const double> reduced) const {
    return inner_.evaluate(expand(reduced));
}

std::vector<std::vector<PathPoint>> SubspaceObjective::probe_paths(std::span<const double> reduced, int every) const {
    return inner_.probe_paths(expand(reduced), every);
}

double SubspaceObjective::constraint(std::span<const double> reduced) const {
    return inner_.constraint(expand(reduced));
}

nlohmann::json SubspaceObjective::settings() const {
    nlohmann::json j = inner_.settings();
    j["free_grains"] = grains_;
    return j;
}

std::vector<int> grains_near_paths(const Medium& m, const std::vector<std::vector<double>>& paths,
                                   double distance) {
    std::vector<int> out;
    const double W = m.domain.width;
    for (std::size_t g = 0; g < m.grains.size(); ++g) {
        const Grain& gr = m.grains[g];
        const double reach = gr.r + distance;
        bool near = false;
        for (const auto& p : paths) {
            for (std::size_t k = 0; k + 1 < p.size() && !near; k += 2) {
                double dx = p[k] - gr.x;
                if (m.domain.periodic_x) dx -= W * std::round(dx / W);
                const double dy = p[k + 1] - gr.y;
                near = dx * dx + dy * dy <= reach * reach;
            }
            if (near) break;
        }
        if (near) out.push_back(static_cast<int>(g));
    }
    return out;
}

}  // namespace droptort
