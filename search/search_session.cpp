#include "search/search_session.hpp"

#include <cmath>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "core/version.hpp"
#include "objectives/search_space.hpp"
#include "search/best_file.hpp"
#include "search/registry.hpp"

namespace droptort {

const RobustnessLevel* SearchOutcome::level(const std::string& name) const {
    if (name == "inlet") {
        for (const RobustnessLevel& l : held_out)
            if (l.inlet) return &l;
        return nullptr;
    }
    double eps = 0.0;
    try {
        std::size_t used = 0;
        eps = std::stod(name, &used);
        if (used != name.size()) return nullptr;
    } catch (const std::exception&) {
        return nullptr;
    }
    for (const RobustnessLevel& l : held_out)
        if (!l.inlet && l.epsilon == eps) return &l;
    return nullptr;
}

SearchSession::SearchSession(SearchConfig config, Medium start, std::unique_ptr<Optimizer> optimizer)
    : config_(std::move(config)), start_(std::move(start)), optimizer_(std::move(optimizer)) {
    if (start_.grains.empty()) throw InputError("medium", "has no grains to move");
    config_.params.validate();
    config_.objective.validate();
    config_.robustness.validate();
    if (!optimizer_) optimizer_ = make_optimizer(config_.optimizer, config_.optimizer_settings);
    // What the search records is what it runs: the optimizer's resolved settings.
    config_.optimizer = optimizer_->name();
    config_.optimizer_settings = optimizer_->settings();
    config_.encoding.validate(static_cast<int>(start_.grains.size()));
    space_ = std::make_unique<SearchObjective>(start_, config_.params, config_.objective, config_.seed,
                                               config_.restrict_distance, config_.encoding);
}

SearchProgress SearchSession::progress() const {
    const Progress& src = shared_progress_ ? *shared_progress_ : progress_;
    SearchProgress p;
    p.evaluations = src.evaluations.load();
    p.failed = src.failed.load();
    const double best = src.best.load();
    p.best = best > -1e300 ? best : NAN;
    p.resumed = resumed_.load();
    const Evaluator* ev = running_.load();
    p.seconds = ev ? ev->elapsed() : seconds_.load();
    p.cpu_seconds = ev ? ev->elapsed_cpu() : cpu_seconds_.load();
    p.max_evaluations = config_.evaluations;
    p.max_seconds = config_.seconds;
    p.max_cpu_seconds = config_.cpu_seconds;
    return p;
}

SearchOutcome SearchSession::run() {
    if (ran_) throw std::logic_error("a search session runs once");
    ran_ = true;
    Budget budget;
    budget.max_evaluations = config_.evaluations;
    budget.max_seconds = config_.seconds;
    budget.max_cpu_seconds = config_.cpu_seconds;
    if (config_.target) {
        budget.has_target = true;
        budget.target = *config_.target;
    }
    budget.cancel = &stop_;
    budget.progress = shared_progress_ ? shared_progress_ : &progress_;
    resumed_ = static_cast<long>(resume_.size());
    Evaluator ev(objective(), budget, resume_.empty() ? 0.0 : resume_.back().wall,
                 resume_.empty() ? 0.0 : resume_.back().cpu);
    ev.set_replay(std::move(resume_));
    resume_.clear();
    ev.set_farm(farm_);
    if (hooks_.trace) ev.set_sink(hooks_.trace);
    if (hooks_.checkpoint) ev.set_checkpoint(hooks_.checkpoint);

    SearchOutcome o;
    running_ = &ev;
    try {
        ev.evaluate_start();  // evaluation 1 for every optimizer: the reference
        optimizer_->run(ev, config_.seed);
    } catch (...) {
        o.error = std::current_exception();
    }
    o.wall_seconds = ev.elapsed();
    o.cpu_seconds = ev.elapsed_cpu();
    seconds_ = o.wall_seconds;
    cpu_seconds_ = o.cpu_seconds;
    running_ = nullptr;
    o.evaluations = ev.count();
    o.failed = ev.failed();
    o.stop_reason = o.error ? "error" : ev.stop_reason();
    o.best = ev.best();
    o.start = ev.start_evaluation();
    o.improvements = ev.improvements();
    o.start_porosity = space_->full().start_porosity();
    o.archive = optimizer_->archive();

    // The judgement: the best layout (the start's if nothing feasible was found) on the middle
    // start, with its path, and on the held-out starts.
    o.best_layout = space_->full_layout(o.best ? o.best->layout : objective().space().start);
    o.best_medium = with_layout(start_, o.best_layout);
    o.best_medium.porosity = measured_porosity(o.best_medium);
    o.best_medium.generator.kind = "search";
    SimOptions so;
    so.record_path = true;
    const double mid[] = {0.5 * start_.domain.width};
    o.middle = simulate_droplets(o.best_medium, config_.params, mid, so).front();
    o.held_out = held_out_robustness(o.best_medium, config_.params, config_.robustness, config_.seed);
    return o;
}

nlohmann::json SearchSession::best_json(const SearchOutcome& o) const {
    const Evaluation e = o.best ? o.best->e : o.start.value_or(Evaluation{});
    return {
        {"schema", kBestSchema},
        {"medium", medium_to_json(o.best_medium)},
        {"params", params_to_json(config_.params)},
        {"objective", {{"name", objective().name()}, {"settings", objective().settings()}}},
        {"optimizer", {{"name", optimizer_->name()}, {"settings", optimizer_->settings()}}},
        {"seed", config_.seed},
        {"evaluations", o.evaluations},
        {"failed_evaluations", o.failed},
        {"best_evaluation", o.best ? o.best->index : 0},
        {"stop_reason", o.stop_reason},
        {"value", e.value},
        {"tortuosity", o.middle.tortuosity},
        {"single_status", to_string(o.middle.status)},
        {"porosity", o.best_medium.porosity},
        {"start_porosity", o.start_porosity},
        {"stuck_fraction", e.stuck_fraction},
        {"robustness", robustness_to_json(o.held_out)},
        {"wall_seconds", o.wall_seconds},
        {"provenance", {{"version", version_string()}}},
    };
}

}  // namespace droptort
