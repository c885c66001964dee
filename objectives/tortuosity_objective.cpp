#include "objectives/tortuosity_objective.hpp"

#include <algorithm>
#include <cmath>

#include "core/droplet_result.hpp"
#include "core/input_error.hpp"
#include "core/random_stream.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"

namespace droptort {

namespace {
// Random stream of a seed reserved for the objective's start offsets (stream 0 draws media).
constexpr std::uint64_t kOffsetStream = 0x0ff5e7;
// ... and the inlet starts' (its own stream, so adding them leaves the u_k as they were).
constexpr std::uint64_t kInletOffsetStream = 0x1a1e7ull << 40;
}  // namespace

void ObjectiveSettings::validate() const {
    auto bad = [](const char* f, const std::string& why) { throw InputError(f, why); };
    if (kind != "single" && kind != "robust") bad("kind", "must be \"single\" or \"robust\" (got \"" + kind + "\")");
    if (starts < 1 || starts > 4096) bad("starts", "must be an integer in [1, 4096]");
    if (!(std::isfinite(jitter) && jitter >= 0.0 && jitter <= 0.5)) bad("jitter", "must be in [0, 0.5]");
    if (!offsets.empty() && static_cast<int>(offsets.size()) != starts)
        bad("offsets", "must hold exactly 'starts' values");
    for (double u : offsets)
        if (!(std::isfinite(u) && u >= -1.0 && u <= 1.0)) bad("offsets", "values must be in [-1, 1]");
    if (inlet_starts < 0 || inlet_starts > 4096) bad("inlet_starts", "must be an integer in [0, 4096]");
    if (kind == "single" && inlet_starts > 0) bad("inlet_starts", "must be 0 with kind \"single\"");
    if (!inlet_offsets.empty() && static_cast<int>(inlet_offsets.size()) != inlet_starts)
        bad("inlet_offsets", "must hold exactly 'inlet_starts' values");
    for (double v : inlet_offsets)
        if (!(std::isfinite(v) && v >= 0.0 && v < 1.0)) bad("inlet_offsets", "values must be in [0, 1)");
    if (!std::isfinite(stuck_value)) bad("stuck_value", "must be finite");
    if (!(max_stuck_fraction >= 0.0 && max_stuck_fraction <= 1.0)) bad("max_stuck_fraction", "must be in [0, 1]");
    if (!(porosity_tolerance > 0.0 && porosity_tolerance <= 1.0)) bad("porosity_tolerance", "must be in (0, 1]");
    if (infeasible != "reject" && infeasible != "penalty")
        bad("infeasible", "must be \"reject\" or \"penalty\" (got \"" + infeasible + "\")");
    if (!(std::isfinite(penalty) && penalty >= 0.0)) bad("penalty", "must be >= 0");
}

TortuosityObjective::TortuosityObjective(Medium start, SimParams params, ObjectiveSettings settings,
                                         std::uint64_t seed)
    : base_(std::move(start)), params_(params), settings_(std::move(settings)) {
    settings_.validate();
    params_.validate();
    space_ = search_space_of(base_);
    phi0_ = measured_porosity(base_);
    const double x0 = 0.5 * base_.domain.width;
    if (settings_.kind == "single") {
        settings_.starts = 1;
        settings_.jitter = 0.0;
        settings_.offsets = {0.0};
    } else if (settings_.offsets.empty()) {
        RandomStream rng(seed, kOffsetStream);
        for (int k = 0; k < settings_.starts; ++k) settings_.offsets.push_back(rng.uniform(-1.0, 1.0));
    }
    for (double u : settings_.offsets) starts_.push_back(x0 + settings_.jitter * u);
    if (settings_.inlet_offsets.empty()) {
        RandomStream rng(seed, kInletOffsetStream);
        for (int k = 0; k < settings_.inlet_starts; ++k) settings_.inlet_offsets.push_back(rng.uniform(0.0, 1.0));
    }
    const double w = base_.domain.width / std::max(1, settings_.inlet_starts);
    for (int k = 0; k < settings_.inlet_starts; ++k)
        starts_.push_back((k + settings_.inlet_offsets[static_cast<std::size_t>(k)]) * w);
}

nlohmann::json objective_settings_to_json(const ObjectiveSettings& s) {
    nlohmann::json j = {{"kind", s.kind},
                        {"starts", s.starts},
                        {"jitter", s.jitter},
                        {"stuck_value", s.stuck_value},
                        {"max_stuck_fraction", s.max_stuck_fraction},
                        {"porosity_tolerance", s.porosity_tolerance},
                        {"infeasible", s.infeasible},
                        {"penalty", s.penalty}};
    if (s.inlet_starts > 0) j["inlet_starts"] = s.inlet_starts;
    if (!s.offsets.empty()) j["offsets"] = s.offsets;
    if (!s.inlet_offsets.empty()) j["inlet_offsets"] = s.inlet_offsets;
    return j;
}

// The resolved settings (the constructor has drawn every offset), so a best.json replays them.
nlohmann::json TortuosityObjective::settings() const {
    nlohmann::json j = objective_settings_to_json(settings_);
    j["start_porosity"] = phi0_;
    return j;
}

double TortuosityObjective::constraint(std::span<const double> layout) const {
    return std::abs(measured_porosity(with_layout(base_, layout)) - phi0_) - settings_.porosity_tolerance;
}

Evaluation TortuosityObjective::score(const Medium& m, const std::vector<DropletResult>& drops) const {
    Evaluation e;
    e.porosity = m.porosity;
    e.violation = std::max(0.0, std::abs(m.porosity - phi0_) - settings_.porosity_tolerance);
    int stuck = 0, exited = 0;
    double sum_exited = 0.0;
    double sum = 0.0;  // stuck starts count as stuck_value, failed ones as 0; in start order
    std::vector<int> touched;
    for (const DropletResult& d : drops) {
        e.steps += d.steps;
        touched.insert(touched.end(), d.touched_grains.begin(), d.touched_grains.end());
        if (d.status == Status::failed) {
            ++e.failed;
        } else if (d.status == Status::stuck) {
            ++stuck;
            sum += settings_.stuck_value;
        } else {
            ++exited;
            sum_exited += d.tortuosity;
            sum += d.tortuosity;
        }
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    e.touched_grains = std::move(touched);
    const double n = static_cast<double>(drops.size());
    e.stuck_fraction = stuck / n;
    e.tortuosity = exited > 0 ? sum_exited / exited : 0.0;
    e.value = sum / n;
    if (e.failed > 0) e.status = "failed";
    else if (settings_.kind == "single" ? stuck > 0 : e.stuck_fraction > settings_.max_stuck_fraction) e.status = "stuck";
    else if (e.violation > 0.0) e.status = "porosity";
    else e.status = "ok";
    e.feasible = e.status == "ok";
    if (e.feasible) e.fitness = e.value;
    else if (settings_.infeasible == "reject" || e.failed > 0) e.fitness = 0.0;
    else e.fitness = e.value - settings_.penalty * (1.0 + e.violation / settings_.porosity_tolerance);
    return e;
}

Evaluation TortuosityObjective::evaluate(std::span<const double> layout) const {
    Medium m = with_layout(base_, layout);
    for (const Grain& g : m.grains) {
        if (!std::isfinite(g.x) || !std::isfinite(g.y)) {
            Evaluation e;
            e.status = "failed";
            e.failed = 1;
            return e;
        }
    }
    m.porosity = measured_porosity(m);
    return score(m, simulate_droplets(m, params_, starts_));
}

}  // namespace droptort

namespace droptort {

std::vector<std::vector<PathPoint>> TortuosityObjective::probe_paths(std::span<const double> layout, int every) const {
    SimOptions o;
    o.path_every = std::max(1, every);
    std::vector<std::vector<PathPoint>> paths;
    for (DropletResult& d : simulate_droplets(with_layout(base_, layout), params_, starts_, o))
        paths.push_back(std::move(d.path));
    return paths;
}

}  // namespace droptort
