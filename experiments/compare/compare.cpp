#include "experiments/compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "search/search_session.hpp"
#include "experiments/compare/statistics.hpp"
#include "experiments/sweep/sweep.hpp"
#include "objectives/search_space.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"

namespace droptort {

namespace {

using nlohmann::json;

// Doubles in CSV: the shortest text is not needed, exactness is (%.17g reads back).
std::string g17(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

std::string csv_quoted(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return out + "\"";
}

json describe_json(const stats::Describe& d) {
    return {{"n", d.n},
            {"mean", finite_or_null(d.mean)},
            {"se", finite_or_null(d.se)},
            {"median", finite_or_null(d.median)},
            {"q1", finite_or_null(d.q1)},
            {"q3", finite_or_null(d.q3)},
            {"min", finite_or_null(d.min)},
            {"max", finite_or_null(d.max)}};
}

std::string fixed(double v, int digits = 4) {
    if (std::isnan(v)) return "-";
    if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
    char b[40];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

std::string pvalue(double p) {
    char b[40];
    std::snprintf(b, sizeof b, p < 1e-3 ? "%.1e" : "%.3f", p);
    return b;
}

// Evaluation counts at which curves are sampled: every one up to 1000, else about 400
// geometrically spaced (and the last).
std::vector<long> curve_grid(long budget) {
    std::vector<long> g;
    if (budget <= 1000) {
        for (long e = 1; e <= budget; ++e) g.push_back(e);
        return g;
    }
    for (int i = 0; i < 400; ++i) {
        const long e = std::lround(std::pow(static_cast<double>(budget), i / 399.0));
        if (g.empty() || e > g.back()) g.push_back(e);
    }
    if (g.back() != budget) g.push_back(budget);
    return g;
}

// Best so far of a run after e evaluations (NaN before its first feasible one).
double best_at(const RunResult& r, long e) {
    double b = NAN;
    for (const TracePoint& p : r.trace) {
        if (p.evaluation > e) break;
        b = p.best;
    }
    return b;
}

std::vector<long> trace_evaluations(const RunResult& r) {
    std::vector<long> v;
    for (const TracePoint& p : r.trace) v.push_back(p.evaluation);
    return v;
}

std::vector<double> trace_bests(const RunResult& r) {
    std::vector<double> v;
    for (const TracePoint& p : r.trace) v.push_back(p.best);
    return v;
}

}  // namespace

std::vector<RunKey> compare_runs(const CompareConfig& c) {
    std::vector<RunKey> v;
    int id = 0;
    for (int o = 0; o < static_cast<int>(c.objectives.size()); ++o)
        for (int a = 0; a < static_cast<int>(c.optimizers.size()); ++a)
            for (int i = 0; i < c.instances; ++i)
                for (int s = 0; s < static_cast<int>(c.seeds.size()); ++s)
                    v.push_back({id++, o, a, i, s});
    return v;
}

std::uint64_t search_seed(const CompareConfig& c, const RunKey& k) {
    return medium_seed(c.seeds[static_cast<std::size_t>(k.seed_index)], k.instance, 0);
}

std::vector<Medium> compare_instances(const CompareConfig& c) {
    std::vector<Medium> v;
    for (int i = 0; i < c.instances; ++i) {
        MediumSpec s = c.medium;
        s.seed = c.medium.seed + static_cast<std::uint64_t>(i);
        v.push_back(generate_medium(s));
    }
    return v;
}

RunResult run_compare_one(const CompareConfig& c, const std::vector<Medium>& instances,
                          const RunKey& k, Progress* progress) {
    const CompareObjective& ob = c.objectives[static_cast<std::size_t>(k.objective)];
    const CompareOptimizer& oa = c.optimizers[static_cast<std::size_t>(k.optimizer)];
    SearchConfig sc;
    sc.params = c.params;
    sc.objective = ob.settings;
    sc.optimizer = oa.name;
    sc.optimizer_settings = oa.settings;
    sc.encoding = oa.encoding;
    sc.evaluations = c.evaluations;
    sc.evaluations_given = true;
    sc.robustness = c.held_out;
    sc.seed = search_seed(c, k);
    SearchSession session(sc, instances[static_cast<std::size_t>(k.instance)]);
    if (progress) session.count_into(progress);

    RunResult r;
    r.run = k.run;
    TracePoint last;
    bool last_kept = true;
    double best = NAN;
    SearchHooks hooks;
    hooks.trace = [&](const EvalRecord& e) {  // called in evaluation order
        last = {e.index, e.wall, e.e.value, e.best, e.e.feasible, e.e.status};
        const bool improved = std::isfinite(e.best) && !(e.best <= best);
        last_kept = e.index == 1 || improved;
        if (last_kept) r.trace.push_back(last);
        if (std::isfinite(e.best)) best = e.best;
    };
    session.set_hooks(std::move(hooks));
    const SearchOutcome o = session.run();
    if (o.error) std::rethrow_exception(o.error);
    if (!last_kept) r.trace.push_back(last);

    r.evaluations = o.evaluations;
    r.stop_reason = o.stop_reason;
    r.wall_seconds = o.wall_seconds;
    r.start_value = o.start ? o.start->value : NAN;
    // With no feasible evaluation the recommendation is the start layout itself (the outcome's).
    r.best_value = r.best_tortuosity = r.best_porosity = r.best_stuck_fraction = NAN;
    if (o.best) {
        r.best_value = o.best->e.value;
        r.best_evaluation = o.best->index;
        r.best_tortuosity = o.best->e.tortuosity;
        r.best_porosity = o.best->e.porosity;
        r.best_stuck_fraction = o.best->e.stuck_fraction;
    }
    r.best_layout = o.best_layout;
    r.held_out = o.held_out;
    for (const RobustnessLevel& l : r.held_out)
        if (!l.inlet && l.epsilon == c.headline_epsilon) r.headline = l.mean;
    return r;
}

json run_to_json(const CompareConfig& c, const RunKey& k, const RunResult& r) {
    json trace = json::array();
    for (const TracePoint& p : r.trace)
        trace.push_back({p.evaluation, p.wall, finite_or_null(p.value), finite_or_null(p.best),
                         p.feasible, p.status});
    return {{"run", r.run},
            {"objective", c.objectives[static_cast<std::size_t>(k.objective)].label},
            {"optimizer", c.optimizers[static_cast<std::size_t>(k.optimizer)].label},
            {"instance", k.instance},
            {"seed", c.seeds[static_cast<std::size_t>(k.seed_index)]},
            {"search_seed", search_seed(c, k)},
            {"evaluations", r.evaluations},
            {"stop_reason", r.stop_reason},
            {"start_value", finite_or_null(r.start_value)},
            {"best_value", finite_or_null(r.best_value)},
            {"best_evaluation", r.best_evaluation},
            {"best_tortuosity", finite_or_null(r.best_tortuosity)},
            {"best_porosity", finite_or_null(r.best_porosity)},
            {"best_stuck_fraction", finite_or_null(r.best_stuck_fraction)},
            {"headline", r.headline},
            {"held_out", robustness_to_json(r.held_out)},
            {"wall_seconds", r.wall_seconds},
            {"layout", r.best_layout},
            {"trace", trace}};
}

namespace {

RunResult run_from_json_unchecked(const json& j, const std::string& where) {
    JsonObject o(j, where);
    RunResult r;
    std::string label;
    long instance = 0;
    std::uint64_t seed = 0;
    o.get("run", r.run);
    o.get("objective", label);
    o.get("optimizer", label);
    o.get("instance", instance);
    o.get("seed", seed);
    o.get("search_seed", seed);
    o.get("evaluations", r.evaluations);
    o.get("stop_reason", r.stop_reason);
    auto d = [&](const char* key) { return number_or_nan(o.need(key)); };
    r.start_value = d("start_value");
    r.best_value = d("best_value");
    o.get("best_evaluation", r.best_evaluation);
    r.best_tortuosity = d("best_tortuosity");
    r.best_porosity = d("best_porosity");
    r.best_stuck_fraction = d("best_stuck_fraction");
    o.get("headline", r.headline);
    r.held_out = robustness_from_json(o.need("held_out"), o.path_of("held_out"));
    o.get("wall_seconds", r.wall_seconds);
    if (!o.get("layout", r.best_layout)) throw InputError(o.path_of("layout"), "is required");
    const json& trace = o.need("trace");
    if (!trace.is_array()) throw InputError(o.path_of("trace"), "must be an array");
    for (const json& p : trace)
        r.trace.push_back({p.at(0).get<long>(), p.at(1).get<double>(), number_or_nan(p.at(2)),
                           number_or_nan(p.at(3)), p.at(4).get<bool>(),
                           p.at(5).get<std::string>()});
    o.finish();
    return r;
}

}  // namespace

RunResult run_from_json(const json& j, const std::string& where) {
    try {
        return run_from_json_unchecked(j, where);
    } catch (const json::exception& e) {
        // A hand-edited or foreign line: mistyped values inside the trace and held-out rows.
        throw InputError(where, std::string("not a compare run record (") + e.what() + ")");
    }
}

CompareOutputs compare_outputs(const CompareConfig& c, const std::vector<RunResult>& results) {
    const std::vector<RunKey> keys = compare_runs(c);
    const std::vector<long> grid = curve_grid(c.evaluations);
    CompareOutputs out;
    // Every optimizer's settings with the registry's defaults filled in.
    std::vector<json> resolved;
    for (const CompareOptimizer& oa : c.optimizers) {
        resolved.push_back(make_optimizer(oa.name, oa.settings)->settings());
        if (oa.encoding.kind != "none") resolved.back()["encoding"] = encoding_settings_to_json(oa.encoding);
    }

    // Raw data: traces and one row per run.
    std::ostringstream traces, runs;
    traces << "# droptort compare traces: per run, evaluation 1, every evaluation that raised the "
              "best so far, "
              "and the last one (the best so far is constant in between)\n"
              "run,objective,optimizer,settings,instance,seed,search_seed,evaluation,wall_seconds,"
              "value,best_"
              "so_far,feasible,status\n";
    runs << "run,objective,optimizer,name,settings,instance,seed,search_seed,evaluations,stop_"
            "reason,start_"
            "value,best_value,"
            "best_evaluation,best_tortuosity,best_porosity,best_stuck_fraction,heldout";
    for (double e : c.held_out.epsilons) {
        char name[40];
        std::snprintf(name, sizeof name, "%g", e);
        runs << ",heldout_mean_" << name << ",heldout_stuck_" << name;
    }
    if (c.held_out.inlet) runs << ",heldout_mean_inlet,heldout_stuck_inlet";
    runs << ",wall_seconds\n";
    for (const RunKey& k : keys) {
        const RunResult& r = results[static_cast<std::size_t>(k.run)];
        const CompareOptimizer& oa = c.optimizers[static_cast<std::size_t>(k.optimizer)];
        const std::string head = std::to_string(k.run) + "," +
                                 c.objectives[static_cast<std::size_t>(k.objective)].label + "," +
                                 oa.label + ",";
        const std::string settings =
            csv_quoted(resolved[static_cast<std::size_t>(k.optimizer)].dump());
        const std::string where = std::to_string(k.instance) + "," +
                                  std::to_string(c.seeds[static_cast<std::size_t>(k.seed_index)]) +
                                  "," + std::to_string(search_seed(c, k));
        for (const TracePoint& p : r.trace) {
            char w[32];
            std::snprintf(w, sizeof w, "%.3f", p.wall);
            traces << head << settings << ',' << where << ',' << p.evaluation << ',' << w << ','
                   << g17(p.value) << ',' << g17(p.best) << ',' << (p.feasible ? 1 : 0) << ','
                   << p.status << '\n';
        }
        runs << head << oa.name << ',' << settings << ',' << where << ',' << r.evaluations << ','
             << r.stop_reason << ',' << g17(r.start_value) << ',' << g17(r.best_value) << ','
             << r.best_evaluation << ',' << g17(r.best_tortuosity) << ',' << g17(r.best_porosity)
             << ',' << g17(r.best_stuck_fraction) << ',' << g17(r.headline);
        for (const RobustnessLevel& l : r.held_out)
            runs << ',' << g17(l.mean) << ',' << g17(l.stuck_fraction);
        char w[32];
        std::snprintf(w, sizeof w, "%.3f", r.wall_seconds);
        runs << ',' << w << '\n';
    }
    out.traces_csv = traces.str();
    out.runs_csv = runs.str();

    std::ostringstream curves, ecdf_csv, md;
    curves << "objective,optimizer,evaluation,runs,median,q1,q3\n";
    ecdf_csv << "objective,optimizer,evaluation,fraction\n";
    md << "# droptort compare\n\n"
       << c.optimizers.size() << " optimizers x " << c.objectives.size() << " objectives x "
       << c.instances << " instances x " << c.seeds.size() << " seeds, " << c.evaluations
       << " evaluations per run. "
       << "Held-out metric: mean T over " << c.held_out.starts
       << " fresh starts at ε = " << g17(c.headline_epsilon)
       << " (stuck counted as 0) of each run's best layout. p: two-sided Mann-Whitney U of the "
          "held-out metric "
       << "against `" << c.reference
       << "`, Holm-corrected within each objective. ERT: expected evaluations to "
       << "reach the target (COCO).\n";

    json objectives = json::array();
    for (int o = 0; o < static_cast<int>(c.objectives.size()); ++o) {
        const CompareObjective& ob = c.objectives[static_cast<std::size_t>(o)];
        std::vector<std::vector<const RunResult*>> by_opt(c.optimizers.size());
        std::vector<double> finals;
        for (const RunKey& k : keys)
            if (k.objective == o) {
                by_opt[static_cast<std::size_t>(k.optimizer)].push_back(
                    &results[static_cast<std::size_t>(k.run)]);
                finals.push_back(results[static_cast<std::size_t>(k.run)].best_value);
            }
        // Targets: given, or the deciles of every run's final best value of this objective.
        std::vector<double> targets = ob.targets;
        const bool derived = targets.empty();
        if (derived) {
            std::vector<double> v;
            for (double f : finals)
                if (std::isfinite(f)) v.push_back(f);
            for (int q = 1; q <= 9 && !v.empty(); ++q)
                targets.push_back(stats::quantile(v, q / 10.0));
            targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
        }

        std::size_t ref = 0;
        for (std::size_t a = 0; a < c.optimizers.size(); ++a)
            if (c.optimizers[a].label == c.reference) ref = a;
        auto headlines = [&](std::size_t a) {
            std::vector<double> v;
            for (const RunResult* r : by_opt[a]) v.push_back(r->headline);
            return v;
        };
        std::vector<stats::MannWhitney> tests(c.optimizers.size());
        std::vector<double> ps;
        for (std::size_t a = 0; a < c.optimizers.size(); ++a)
            if (a != ref) {
                tests[a] = stats::mann_whitney_u(headlines(a), headlines(ref));
                ps.push_back(tests[a].p);
            }
        const std::vector<double> holm = stats::holm(ps);
        std::vector<double> medians;
        for (std::size_t a = 0; a < c.optimizers.size(); ++a)
            medians.push_back(stats::describe(headlines(a)).median);
        std::vector<std::size_t> order(c.optimizers.size());
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
            const double mx = std::isnan(medians[x]) ? -INFINITY : medians[x],
                         my = std::isnan(medians[y]) ? -INFINITY : medians[y];
            return mx > my;
        });
        std::vector<int> rank(c.optimizers.size());
        for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i) + 1;

        json per = json::array(), ranking = json::array();
        std::vector<std::string> md_rows(c.optimizers.size()), md_ert(c.optimizers.size());
        std::size_t holm_i = 0;
        for (std::size_t a = 0; a < c.optimizers.size(); ++a) {
            const CompareOptimizer& oa = c.optimizers[a];
            const auto& rs = by_opt[a];
            std::vector<double> fin, wall, spent;
            for (const RunResult* r : rs) {
                fin.push_back(r->best_value);
                wall.push_back(r->wall_seconds);
                spent.push_back(static_cast<double>(r->evaluations));
            }
            const stats::Describe held = stats::describe(headlines(a)), best = stats::describe(fin);
            json by_eps = json::array();
            for (std::size_t l = 0; l < c.held_out.epsilons.size(); ++l) {
                std::vector<double> m;
                for (const RunResult* r : rs) m.push_back(r->held_out.at(l).mean);
                by_eps.push_back({{"epsilon", c.held_out.epsilons[l]},
                                  {"mean_t", describe_json(stats::describe(m))}});
            }
            if (c.held_out.inlet) {  // the level after the epsilons
                std::vector<double> m, stuck;
                for (const RunResult* r : rs) {
                    const RobustnessLevel& l = r->held_out.at(c.held_out.epsilons.size());
                    m.push_back(l.mean);
                    stuck.push_back(l.stuck_fraction);
                }
                by_eps.push_back({{"level", "inlet"},
                                  {"epsilon", nullptr},
                                  {"mean_t", describe_json(stats::describe(m))},
                                  {"stuck_fraction", describe_json(stats::describe(stuck))}});
            }
            json tj = json::array();
            std::vector<long> pairs;
            std::string ert_cells;
            for (double t : targets) {
                std::vector<stats::TargetHit> hits;
                for (const RunResult* r : rs) {
                    hits.push_back({stats::first_hit(trace_evaluations(*r), trace_bests(*r), t),
                                    r->evaluations});
                    pairs.push_back(hits.back().hit);
                }
                long succ = 0;
                for (const auto& h : hits) succ += h.hit > 0;
                const double e = stats::ert(hits);
                tj.push_back(
                    {{"target", t},
                     {"successes", succ},
                     {"runs", hits.size()},
                     {"success_rate", hits.empty() ? 0.0 : static_cast<double>(succ) / hits.size()},
                     {"ert", finite_or_null(e)}});
                ert_cells += " | " + fixed(e, 0) + " (" + std::to_string(succ) + "/" +
                             std::to_string(hits.size()) + ")";
            }
            json row = {{"optimizer", oa.label},
                        {"name", oa.name},
                        {"settings", resolved[a]},
                        {"runs", rs.size()},
                        {"rank", rank[a]},
                        {"held_out", describe_json(held)},
                        {"held_out_by_epsilon", by_eps},
                        {"final_best", describe_json(best)},
                        {"evaluations_mean", stats::describe(spent).mean},
                        {"targets", tj},
                        {"wall_seconds", describe_json(stats::describe(wall))}};
            std::string p_cells = " | reference | ";
            if (a != ref) {
                const stats::MannWhitney& m = tests[a];
                const double n12 = static_cast<double>(rs.size() * by_opt[ref].size());
                row["versus_reference"] = {{"reference", c.reference},
                                           {"u", m.u},
                                           {"z", m.z},
                                           {"p", m.p},
                                           {"p_holm", holm[holm_i]},
                                           {"exact", m.exact},
                                           {"a12", n12 > 0 ? m.u / n12 : NAN}};
                p_cells = " | " + pvalue(m.p) + " | " + pvalue(holm[holm_i]);
                ++holm_i;
            }
            per.push_back(row);
            md_rows[a] = "| " + std::to_string(rank[a]) + " | " + oa.label + " | " +
                         std::to_string(rs.size()) + " | " + fixed(held.median) + " [" +
                         fixed(held.q1) + ", " + fixed(held.q3) + "] | " + fixed(held.mean) +
                         " ± " + fixed(held.se) + " | " + fixed(best.median) + " [" +
                         fixed(best.q1) + ", " + fixed(best.q3) + "]" + p_cells + " | " +
                         fixed(stats::describe(wall).median, 1) + " |";
            md_ert[a] = "| " + oa.label + ert_cells + " |";

            // Curves: median and IQR of the best so far; ECDF of the (run, target) pairs.
            for (long e : grid) {
                std::vector<double> v;
                for (const RunResult* r : rs) v.push_back(best_at(*r, e));
                const stats::Describe d = stats::describe(v);
                curves << ob.label << ',' << oa.label << ',' << e << ',' << d.n << ','
                       << g17(d.median) << ',' << g17(d.q1) << ',' << g17(d.q3) << '\n';
            }
            if (!pairs.empty()) {
                const std::vector<double> f = stats::ecdf(pairs, grid);
                for (std::size_t i = 0; i < grid.size(); ++i)
                    ecdf_csv << ob.label << ',' << oa.label << ',' << grid[i] << ',' << g17(f[i])
                             << '\n';
            }
        }
        for (std::size_t i : order) ranking.push_back(c.optimizers[i].label);
        objectives.push_back({{"objective", ob.label},
                              {"settings", objective_settings_to_json(ob.settings)},
                              {"targets", targets},
                              {"targets_derived", derived},
                              {"reference", c.reference},
                              {"ranking", ranking},
                              {"optimizers", per}});

        md << "\n## Objective `" << ob.label << "`\n\n"
           << "| rank | optimizer | runs | held-out median [IQR] | held-out mean ± SE | final best "
              "median [IQR] | p | "
              "p (Holm) | wall s (median) |\n|---|---|---|---|---|---|---|---|---|\n";
        for (std::size_t i : order) md << md_rows[i] << '\n';
        md << "\nERT in evaluations (successful runs / runs) per target"
           << (derived ? " (deciles of all final bests)" : "") << ":\n\n| optimizer";
        for (double t : targets) md << " | " << fixed(t);
        md << " |\n|---";
        for (std::size_t i = 0; i < targets.size(); ++i) md << "|---";
        md << "|\n";
        for (std::size_t i : order) md << md_ert[i] << '\n';
    }
    out.summary = {
        {"schema", "droptort.compare-summary/1"},
        {"config", compare_config_to_json(c)},
        {"runs", results.size()},
        {"headline",
         {{"metric", "held-out mean T, stuck as 0"},
          {"epsilon", c.headline_epsilon},
          {"starts", c.held_out.starts}}},
        {"test",
         "two-sided Mann-Whitney U against the reference (exact for n <= 8 without ties, else "
         "normal with tie and continuity correction), Holm-Bonferroni within each objective"},
        {"objectives", objectives}};
    out.markdown = md.str();
    out.curves_csv = curves.str();
    out.ecdf_csv = ecdf_csv.str();
    return out;
}

}  // namespace droptort
