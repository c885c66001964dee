#include "objectives/tortuosity_objective.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

const SettingsTable<ObjectiveSettings>& objective_settings_table() {
    using S = ObjectiveSettings;
    static const SettingsTable<S> table = [] {
        const auto robust = [](const S& s) { return s.kind == "robust"; };
        SettingsTable<S> t;
        t.choice("kind", &S::kind, {"single", "robust"},
                 "single: the paper's objective, T of one droplet from the middle top (a stuck droplet makes the "
                 "layout infeasible); robust: mean T over the starts below");
        t.integer("starts", &S::starts, 1, 4096, "K starts at the middle top, x0 + jitter u_k").applies_when(robust, "kind robust");
        t.real("jitter", &S::jitter, closed(0.0, 0.5), "epsilon: the spread of the K starts around the middle")
            .applies_when(robust, "kind robust");
        t.real_list("offsets", &S::offsets, closed(-1.0, 1.0),
                    "the u_k of the K starts (default: drawn once per search from its seed: common random numbers)")
            .applies_when(robust, "kind robust");
        t.boolean("middle", &S::middle,
                  "the first of the K starts is the exact middle (u_0 = 0; the paper's start), the others drawn")
            .applies_when(robust, "kind robust");
        t.integer("inlet_starts", &S::inlet_starts, 0, 4096,
                  "M more starts across the whole top width, one uniform in each strip of width W / M")
            .applies_when(robust, "kind robust");
        t.real_list("inlet_offsets", &S::inlet_offsets, closed_open(0.0, 1.0),
                    "the positions v_k of the M starts within their strips (default: drawn from the seed)")
            .applies_when([](const S& s) { return s.kind == "robust" && s.inlet_starts > 0; },
                          "kind robust and inlet_starts > 0");
        t.real("stuck_value", &S::stuck_value, Range{}, "T a stuck start contributes to the mean");
        t.real("max_stuck_fraction", &S::max_stuck_fraction, closed(0.0, 1.0),
               "a layout with more of its starts stuck than this is infeasible")
            .applies_when(robust, "kind robust");
        t.real("porosity_tolerance", &S::porosity_tolerance, open_closed(0.0, 1.0),
               "a layout's porosity must stay within this of the start layout's");
        t.choice("infeasible", &S::infeasible, {"reject", "penalty"},
                 "what an optimizer sees of an infeasible layout: reject, fitness 0; penalty, value - penalty "
                 "(1 + violation / porosity_tolerance)");
        t.real("penalty", &S::penalty, at_least(0.0), "the penalty's weight")
            .applies_when([](const S& s) { return s.infeasible == "penalty"; }, "infeasible penalty");
        t.real("min_gap", &S::min_gap, closed(0.0, 1.0),
               "0: grains may overlap; > 0: every two grains' surfaces stay at least this far apart (a medium that "
               "could be made), a layout closer than that is rejected unsimulated (status gap)");
        t.check([](const S& s, const SettingsTable<S>::Path& at) {
            if (s.kind != "robust") return;
            if (!s.offsets.empty() && static_cast<int>(s.offsets.size()) != s.starts)
                throw InputError(at("offsets"), "must hold exactly 'starts' values");
            if (!s.inlet_offsets.empty() && static_cast<int>(s.inlet_offsets.size()) != s.inlet_starts)
                throw InputError(at("inlet_offsets"), "must hold exactly 'inlet_starts' values");
        });
        return t;
    }();
    return table;
}

void ObjectiveSettings::validate() const {
    // The table's own parsing of what it writes: every range and rule in one place.
    const auto& t = objective_settings_table();
    (void)t.parse(t.to_json(*this), "");
}

ObjectiveSettings objective_settings_from_json(const nlohmann::json& j, const std::string& path,
                                               bool written_by_droptort) {
    nlohmann::json settings = j;
    if (settings.is_object()) settings.erase("start_porosity");  // best.json's note, recomputed
    if (written_by_droptort && settings.is_object() && settings.value("kind", "robust") == "robust") {
        if (!settings.contains("inlet_starts")) settings["inlet_starts"] = 0;
        if (!settings.contains("middle")) settings["middle"] = false;
    }
    return objective_settings_table().parse(settings, path, ObjectiveSettings{}, nullptr, written_by_droptort);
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
        settings_.inlet_starts = 0;  // one start: the middle
        settings_.inlet_offsets.clear();
    } else if (settings_.offsets.empty()) {
        RandomStream rng(seed, kOffsetStream);
        for (int k = 0; k < settings_.starts; ++k) settings_.offsets.push_back(rng.uniform(-1.0, 1.0));
        // The others stay as drawn, so adding the middle changes one start only.
        if (settings_.middle) settings_.offsets.front() = 0.0;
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
    nlohmann::json j = objective_settings_table().to_json(s);
    // Offsets drawn from the seed are not part of a config (a config gives them or not).
    if (s.offsets.empty()) j.erase("offsets");
    if (s.inlet_offsets.empty()) j.erase("inlet_offsets");
    return j;
}

// The resolved settings (the constructor has drawn every offset), so a best.json replays them.
nlohmann::json TortuosityObjective::settings() const {
    nlohmann::json j = objective_settings_to_json(settings_);
    j["start_porosity"] = phi0_;
    return j;
}

double TortuosityObjective::constraint(std::span<const double> layout) const {
    const Medium m = with_layout(base_, layout);
    const double porosity = std::abs(measured_porosity(m) - phi0_) - settings_.porosity_tolerance;
    return settings_.min_gap > 0.0 ? std::max(porosity, settings_.min_gap - min_surface_gap(m)) : porosity;
}

Evaluation TortuosityObjective::score(const Medium& m, const std::vector<DropletResult>& drops) const {
    return tally(m, drops, nullptr, 0);
}

Evaluation TortuosityObjective::tally(const Medium& m, const std::vector<DropletResult>& drops,
                                      const std::vector<std::uint8_t>* ended, long cut_steps) const {
    Evaluation e;
    e.porosity = m.porosity;
    e.violation = violation_of(m.porosity);
    int stuck = 0, exited = 0;
    double sum_exited = 0.0;
    double sum = 0.0;  // stuck starts count as stuck_value, failed ones as 0; in start order
    std::vector<int> touched;
    for (std::size_t k = 0; k < drops.size(); ++k) {
        const DropletResult& d = drops[k];
        if (ended && !(*ended)[k]) {
            e.steps += cut_steps;
            continue;
        }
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

std::optional<Evaluation> TortuosityObjective::before_simulation(Medium& m) const {
    for (const Grain& g : m.grains) {
        if (!std::isfinite(g.x) || !std::isfinite(g.y)) {
            Evaluation e;
            e.status = "failed";
            e.failed = 1;
            return e;
        }
    }
    m.porosity = measured_porosity(m);
    if (settings_.min_gap > 0.0 && min_surface_gap(m) < settings_.min_gap) {
        // Decided without a droplet: grains closer than the gap make no medium that can be made.
        Evaluation e;
        e.status = "gap";
        e.porosity = m.porosity;
        e.violation = violation_of(m.porosity);
        return e;
    }
    return std::nullopt;
}

Evaluation TortuosityObjective::evaluate(std::span<const double> layout) const {
    Medium m = with_layout(base_, layout);
    if (auto e = before_simulation(m)) return *e;
    return score(m, simulate_droplets(m, params_, starts_));
}

std::vector<Evaluation> TortuosityObjective::evaluate_batch(std::span<const std::vector<double>* const> layouts,
                                                            const EvaluationShortcuts& sc,
                                                            std::vector<std::vector<std::vector<PathPoint>>>* paths,
                                                            BatchRecordings* rec) const {
    const std::size_t n = layouts.size();
    std::vector<Evaluation> out(n);
    std::vector<Medium> media(n);
    std::vector<std::uint8_t> simulate(n, 0);
    const bool reject = settings_.infeasible == "reject";
    // The porosity decides a candidate under "reject" when it is out of the band: infeasible
    // and fitness 0 whatever its droplets do (stuck and failed only change the status).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            media[i] = with_layout(base_, *layouts[i]);
            if (auto e = before_simulation(media[i])) {
                out[i] = std::move(*e);
                continue;
            }
            const double phi = media[i].porosity;
            const double violation = violation_of(phi);
            if (reject && violation > 0.0 && ((phi < phi0_ && sc.skip_below_band) || (phi > phi0_ && sc.skip_above_band))) {
                Evaluation& e = out[i];
                e.porosity = phi;
                e.violation = violation;
                e.status = "porosity";
                e.shortcut = "skipped";
                continue;
            }
            simulate[i] = 1;
        }
    });
    // The stop rule: the fewest stuck starts whose share is past max_stuck_fraction (score's
    // own comparison, which only grows with the count), and any failed start.
    DropletGroupStop stop;
    stop.failed = sc.stop_at_failure;
    if (sc.stop_at_stuck && reject) {
        const double total = static_cast<double>(starts_.size());
        for (std::size_t k = 1; k <= starts_.size(); ++k) {
            const bool past = settings_.kind == "single" ? true : static_cast<int>(k) / total > settings_.max_stuck_fraction;
            if (past) {
                stop.stuck = static_cast<int>(k);
                break;
            }
        }
    }
    SimOptions o;
    const bool record = paths && sc.path_every > 0;
    if (record) o.path_every = sc.path_every;
    if (paths) paths->assign(n, {});
    // Racing (EvaluationShortcuts::race_starts): a first round of starts spread over them for
    // every candidate, then the other starts for the candidates whose first round keeps them.
    const std::size_t n_starts = starts_.size();
    const bool race = reject && sc.race_starts > 0 && static_cast<std::size_t>(sc.race_starts) < n_starts;
    std::vector<std::size_t> round_of[2];  // start indices of each round, ascending
    if (race) {
        std::vector<std::uint8_t> first(n_starts, 0);
        for (std::size_t j = 0; j < static_cast<std::size_t>(sc.race_starts); ++j)
            first[j * n_starts / static_cast<std::size_t>(sc.race_starts)] = 1;
        for (std::size_t k = 0; k < n_starts; ++k) round_of[first[k] ? 0 : 1].push_back(k);
    } else {
        for (std::size_t k = 0; k < n_starts; ++k) round_of[0].push_back(k);
    }
    std::vector<double> round_x0s[2];
    for (int r = 0; r < 2; ++r)
        for (std::size_t k : round_of[r]) round_x0s[r].push_back(starts_[k]);
    // Per simulated candidate: every start's result in start order, which have ended, the
    // round-1 stuck count; a candidate leaves the rounds once decided.
    struct Run {
        std::size_t i;
        std::vector<DropletResult> drops;
        std::vector<std::uint8_t> ended;
        int stuck = 0;
    };
    std::vector<Run> runs;
    for (std::size_t i = 0; i < n; ++i)
        if (simulate[i]) runs.push_back({i, std::vector<DropletResult>(n_starts), std::vector<std::uint8_t>(n_starts, 0)});
    // Resumed droplets (BatchRecordings): each round's groups resume from the parent and are
    // recorded; a candidate's recording is its rounds' together.
    std::vector<std::shared_ptr<MediumRecording>> recorded(rec && rec->record ? n : 0);
    if (rec) {
        rec->recorded.assign(n, nullptr);
        rec->resumed_steps.assign(n, 0);
    }
    std::vector<MediumRecording> round_rec;
    // A candidate decided by its stop rule: tally over the starts that ended (a start of a
    // later round never ran, so it adds no steps).
    const auto stopped = [&](Run& c, long decided_at, std::size_t never_ran) {
        Evaluation e = tally(media[c.i], c.drops, &c.ended, decided_at);
        e.steps -= static_cast<long>(never_ran) * std::max(0L, decided_at);
        e.shortcut = "stopped";
        out[c.i] = std::move(e);
    };
    for (int r = 0; r < 2 && !runs.empty(); ++r) {
        if (round_of[r].empty()) break;
        std::vector<DropletGroup> groups;
        std::vector<Run*> live;
        for (Run& c : runs) {
            DropletGroupStop st = stop;
            if (st.stuck > 0) st.stuck -= c.stuck;  // the threshold over every start
            if (stop.stuck > 0 && st.stuck <= 0) {  // decided by the first round's stuck starts
                stopped(c, 0, round_of[1].size());
                continue;
            }
            groups.push_back({&media[c.i], round_x0s[r], st});
            if (rec) groups.back().resume = rec->parent.get();
            live.push_back(&c);
        }
        if (groups.empty()) break;
        round_rec.assign(recorded.empty() ? 0 : groups.size(), MediumRecording{});
        for (std::size_t j = 0; j < round_rec.size(); ++j) groups[j].record = &round_rec[j];
        std::vector<DropletGroupResult> res = simulate_droplet_groups(groups, params_, o);
        std::vector<Run> next;
        for (std::size_t j = 0; j < live.size(); ++j) {
            Run& c = *live[j];
            DropletGroupResult& g = res[j];
            if (rec) {
                // The steps saved, counted as far as the droplets count in the steps.
                for (std::size_t q = 0; q < g.resumed.size(); ++q)
                    rec->resumed_steps[c.i] +=
                        std::min(g.resumed[q], g.ended[q] ? g.drops[q].steps : std::max(0L, g.decided_at));
            }
            if (!recorded.empty()) {
                if (!recorded[c.i]) recorded[c.i] = std::make_shared<MediumRecording>(std::move(round_rec[j]));
                else
                    for (DropletRecording& d : round_rec[j].drops) recorded[c.i]->drops.push_back(std::move(d));
            }
            for (std::size_t q = 0; q < round_of[r].size(); ++q) {
                const std::size_t k = round_of[r][q];
                c.drops[k] = std::move(g.drops[q]);
                c.ended[k] = g.ended[q];
                if (r == 0 && g.ended[q] && c.drops[k].status == Status::stuck) ++c.stuck;
            }
            // Stopped only if some droplet did not end by the decision; otherwise it is complete.
            if (std::find(g.ended.begin(), g.ended.end(), 0) != g.ended.end()) {
                stopped(c, g.decided_at, r == 0 ? round_of[1].size() : 0);
                continue;
            }
            if (r == 0 && race) {
                std::vector<DropletResult> first;
                for (std::size_t k : round_of[0]) first.push_back(c.drops[k]);
                Evaluation e = score(media[c.i], first);
                if (!(e.value >= sc.race_below)) {
                    e.status = e.shortcut = "raced";
                    e.feasible = false;
                    e.fitness = 0.0;
                    out[c.i] = std::move(e);
                    continue;
                }
                next.push_back(std::move(c));
                continue;
            }
            out[c.i] = score(media[c.i], c.drops);
            if (record)
                for (DropletResult& d : c.drops) (*paths)[c.i].push_back(std::move(d.path));
        }
        runs = std::move(next);
    }
    for (std::size_t i = 0; i < recorded.size(); ++i)
        if (recorded[i] && !recorded[i]->drops.empty()) rec->recorded[i] = std::move(recorded[i]);
    return out;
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

// The interface's default, defined here with the objectives that run simulations: each
// layout evaluated on its own, in parallel.
std::vector<Evaluation> Objective::evaluate_batch(std::span<const std::vector<double>* const> layouts,
                                                  const EvaluationShortcuts& shortcuts,
                                                  std::vector<std::vector<std::vector<PathPoint>>>* paths,
                                                  BatchRecordings* recordings) const {
    (void)shortcuts;
    if (recordings) {
        recordings->recorded.assign(layouts.size(), nullptr);
        recordings->resumed_steps.assign(layouts.size(), 0);
    }
    std::vector<Evaluation> out(layouts.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, layouts.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = evaluate(*layouts[i]);
    });
    if (paths) paths->assign(layouts.size(), {});
    return out;
}

}  // namespace droptort
