#include "objectives/search_objective.hpp"

#include "core/input_error.hpp"
#include "core/simulation.hpp"

namespace droptort {

SearchObjective::SearchObjective(const Medium& start, const SimParams& params, const ObjectiveSettings& settings,
                                 std::uint64_t seed, double restrict_distance, const EncodingSettings& encoding)
    : full_(start, params, settings, seed) {
    if (encoding.kind != "none" && restrict_distance > 0.0)
        throw InputError("encoding", "cannot be combined with restrict.distance > 0");
    if (restrict_distance > 0.0) {
        SimOptions so;
        so.record_path = true;
        const auto drops = simulate_droplets(start, params, full_.start_xs(), so);
        std::vector<std::vector<double>> paths;
        for (const DropletResult& d : drops) {
            std::vector<double> xy;
            for (const PathPoint& q : d.path) xy.insert(xy.end(), {q.x, q.y});
            paths.push_back(std::move(xy));
        }
        sub_ = std::make_unique<SubspaceObjective>(full_, grains_near_paths(start, paths, restrict_distance));
        if (sub_->grains().empty()) throw InputError("restrict.distance", "selects no grain: increase it");
    }
    if (encoding.kind != "none") enc_ = std::make_unique<EncodedObjective>(full_, start, encoding, seed);
}

const Objective& SearchObjective::objective() const {
    if (enc_) return *enc_;
    if (sub_) return *sub_;
    return full_;
}

std::vector<double> SearchObjective::full_layout(const std::vector<double>& x) const {
    if (enc_) return enc_->decode(x);
    if (sub_) return sub_->expand(x);
    return x;
}

}  // namespace droptort
