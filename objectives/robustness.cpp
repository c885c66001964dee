#include "objectives/robustness.hpp"

#include <algorithm>
#include <cmath>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/random_stream.hpp"
#include "core/simulation.hpp"

namespace droptort {

namespace {
constexpr std::uint64_t kHeldOutStream = 0x4e1d0u;
}

void RobustnessSettings::validate() const {
    if (starts < 1 || starts > 100000) throw InputError("robustness.starts", "must be an integer in [1, 100000]");
    if (epsilons.size() > 100) throw InputError("robustness.epsilons", "must hold at most 100 values");
    for (double e : epsilons)
        if (!(std::isfinite(e) && e >= 0.0 && e <= 0.5)) throw InputError("robustness.epsilons", "values must be in [0, 0.5]");
    if (epsilons.empty() && !inlet)
        throw InputError("robustness.inlet", "must be true when epsilons is empty (no level to report)");
}

nlohmann::json robustness_settings_to_json(const RobustnessSettings& s) {
    return {{"starts", s.starts}, {"epsilons", s.epsilons}, {"inlet", s.inlet}};
}

RobustnessSettings robustness_settings_from_json(const nlohmann::json& j, const std::string& path,
                                                 RobustnessSettings s) {
    JsonObject o(j, path);
    o.get("starts", s.starts);
    o.get("epsilons", s.epsilons);
    o.get("inlet", s.inlet);
    o.finish();
    s.validate();
    return s;
}

std::vector<std::vector<double>> held_out_starts(const Medium& m, const RobustnessSettings& s, std::uint64_t seed) {
    s.validate();
    RandomStream rng(seed, kHeldOutStream);
    std::vector<double> u(static_cast<std::size_t>(s.starts));
    for (double& x : u) x = rng.uniform(-1.0, 1.0);
    std::vector<std::vector<double>> levels;
    const double x0 = 0.5 * m.domain.width;
    for (double eps : s.epsilons) {
        std::vector<double> xs;
        for (double uk : u) xs.push_back(x0 + eps * uk);
        levels.push_back(std::move(xs));
    }
    if (s.inlet) {
        // Stratified (one start uniform in each strip of width W / N): the width is covered
        // evenly, with the same stream continuing after the offsets.
        const double strip = m.domain.width / s.starts;
        std::vector<double> xs;
        for (int k = 0; k < s.starts; ++k) xs.push_back((k + rng.uniform()) * strip);
        levels.push_back(std::move(xs));
    }
    return levels;
}

std::vector<RobustnessLevel> held_out_robustness(const Medium& m, const SimParams& p,
                                                 const RobustnessSettings& s, std::uint64_t seed) {
    const auto starts = held_out_starts(m, s, seed);
    // All levels in one batch: the many-droplets entry point keeps every core busy.
    std::vector<double> xs;
    for (const auto& level : starts) xs.insert(xs.end(), level.begin(), level.end());
    const auto drops = simulate_droplets(m, p, xs);
    const std::size_t n = static_cast<std::size_t>(s.starts);
    std::vector<RobustnessLevel> out;
    for (std::size_t l = 0; l < starts.size(); ++l) {
        RobustnessLevel r;
        r.inlet = l == s.epsilons.size();
        r.epsilon = r.inlet ? 0.0 : s.epsilons[l];
        r.starts = s.starts;
        std::vector<double> t;
        int stuck = 0;
        double sum = 0.0;
        for (int k = 0; k < s.starts; ++k) {
            const DropletResult& d = drops[l * n + static_cast<std::size_t>(k)];
            if (d.status == Status::exited) {
                t.push_back(d.tortuosity);
                sum += d.tortuosity;
            } else if (d.status == Status::stuck) {
                ++stuck;
            } else {
                ++r.failed;
            }
        }
        r.mean = sum / s.starts;
        r.stuck_fraction = static_cast<double>(stuck) / s.starts;
        if (!t.empty()) {
            r.mean_exited = sum / static_cast<double>(t.size());
            std::sort(t.begin(), t.end());
            const std::size_t e = t.size();
            r.median = e % 2 ? t[e / 2] : 0.5 * (t[e / 2 - 1] + t[e / 2]);
            r.min = t.front();
        }
        out.push_back(r);
    }
    return out;
}

nlohmann::json robustness_to_json(const std::vector<RobustnessLevel>& levels) {
    nlohmann::json a = nlohmann::json::array();
    for (const RobustnessLevel& r : levels)
        a.push_back({{"level", r.inlet ? "inlet" : "epsilon"},
                     {"epsilon", r.inlet ? nlohmann::json(nullptr) : nlohmann::json(r.epsilon)},
                     {"starts", r.starts},
                     {"mean", r.mean},
                     {"mean_exited", r.mean_exited},
                     {"median", r.median},
                     {"min", r.min},
                     {"stuck_fraction", r.stuck_fraction},
                     {"failed", r.failed}});
    return a;
}

std::vector<RobustnessLevel> robustness_from_json(const nlohmann::json& j, const std::string& path) {
    if (!j.is_array()) throw InputError(path, "must be an array");
    std::vector<RobustnessLevel> levels;
    for (const nlohmann::json& l : j) {
        JsonObject lo(l, path);
        RobustnessLevel v;
        std::string level = "epsilon";
        lo.get("level", level);
        if (level != "epsilon" && level != "inlet")
            throw InputError(lo.path_of("level"), "must be \"epsilon\" or \"inlet\" (got \"" + level + "\")");
        v.inlet = level == "inlet";
        if (v.inlet) {
            const nlohmann::json* eps = lo.raw("epsilon");
            if (eps && !eps->is_null()) throw InputError(lo.path_of("epsilon"), "must be null for the inlet level");
        } else {
            lo.get("epsilon", v.epsilon);
        }
        lo.get("starts", v.starts);
        lo.get("mean", v.mean);
        lo.get("mean_exited", v.mean_exited);
        lo.get("median", v.median);
        lo.get("min", v.min);
        lo.get("stuck_fraction", v.stuck_fraction);
        lo.get("failed", v.failed);
        lo.finish();
        levels.push_back(v);
    }
    return levels;
}

}  // namespace droptort
