#include "search/pagmo_optimizer.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/input_error.hpp"
#include "core/random_stream.hpp"
#include "search/multi_start.hpp"
#include "search/pagmo_problem.hpp"

namespace droptort {

namespace {

constexpr double kBig = 1e300;

// Settings shared by several algorithms.
PagmoParam tol(const char* name) { return {name, 0.0, 0.0, kBig, false, "stop when the population is this flat (0: never; restarts would follow)"}; }
PagmoParam rate(const char* name) { return {name, -1.0, -1.0, 1.0, false, "-1: automatic"}; }
PagmoParam sigma0() { return {"sigma0", 0.02, 1e-12, 1.0, false, "initial step size, a fraction of the box width"}; }
PagmoParam force_bounds() { return {"force_bounds", 1.0, 0.0, 1.0, true, "1: clip samples to the box (0: the objective wraps x and reflects y)"}; }
std::vector<PagmoParam> pso_params() {
    return {{"omega", 0.7298, 0.0, 1.0, false, "inertia weight (constriction factor in variants 5, 6)"},
            {"eta1", 2.05, 0.0, 4.0, false, "pull towards the particle's best"},
            {"eta2", 2.05, 0.0, 4.0, false, "pull towards the neighbourhood's best"},
            {"max_vel", 0.02, 1e-12, 1.0, false, "maximum velocity, a fraction of the box width"},
            {"variant", 5, 1, 6, true, "pagmo's PSO variant"},
            {"neighb_type", 2, 1, 4, true, "1 gbest, 2 lbest, 3 von Neumann, 4 adaptive random"},
            {"neighb_param", 4, 1, 1000, true, "neighbourhood size (lbest, adaptive random)"}};
}

}  // namespace

const std::vector<PagmoAlgorithmInfo>& pagmo_algorithms() {
    static const std::vector<PagmoAlgorithmInfo> list = {
        {"cmaes", "CMA-ES, covariance matrix adaptation evolution strategy", 16, 5, 1, false,
         {sigma0(), rate("cc"), rate("cs"), rate("c1"), rate("cmu"), tol("ftol"), tol("xtol"), force_bounds()}, {},
         "N. Hansen, A. Ostermeier, Completely derandomized self-adaptation in evolution strategies, Evol. Comput. 9, 159 (2001)"},
        {"xnes", "xNES, exponential natural evolution strategy", 16, 5, 1, false,
         {sigma0(), rate("eta_mu"), rate("eta_sigma"), rate("eta_b"), tol("ftol"), tol("xtol"), force_bounds()}, {},
         "T. Glasmachers, T. Schaul, Y. Sun, D. Wierstra, J. Schmidhuber, Exponential natural evolution strategies, GECCO 2010, 393"},
        {"sade", "SADE, self-adaptive differential evolution (jDE / iDE)", 20, 7, 1, false,
         {{"variant", 2, 1, 18, true, "mutation variant"},
          {"variant_adptv", 1, 1, 2, true, "1 jDE, 2 iDE adaptation"},
          tol("ftol"), tol("xtol")}, {},
         "J. Brest, S. Greiner, B. Boskovic, M. Mernik, V. Zumer, Self-adapting control parameters in differential evolution, IEEE Trans. Evol. Comput. 10, 646 (2006); S. M. Elsayed, R. A. Sarker, D. L. Essam, CEC 2011, 1041"},
        {"de", "DE, differential evolution", 20, 7, 1, false,
         {{"F", 0.8, 0.0, 1.0, false, "weight of the difference vector"},
          {"CR", 0.9, 0.0, 1.0, false, "crossover probability"},
          {"variant", 2, 1, 10, true, "mutation variant"},
          tol("ftol"), tol("xtol")}, {},
         "R. Storn, K. Price, Differential evolution, a simple and efficient heuristic for global optimization over continuous spaces, J. Global Optim. 11, 341 (1997)"},
        {"de1220", "DE 1220, differential evolution adapting its mutation variant too", 20, 7, 1, false,
         {{"variant_adptv", 1, 1, 2, true, "1 jDE, 2 iDE adaptation"}, tol("ftol"), tol("xtol")}, {},
         "pagmo's own self-adaptive DE (F. Biscani, D. Izzo, pagmo2); after J. Brest et al., IEEE Trans. Evol. Comput. 10, 646 (2006)"},
        {"pso", "PSO, particle swarm optimization", 20, 2, 1, false, pso_params(), {},
         "R. Poli, J. Kennedy, T. Blackwell, Particle swarm optimization, Swarm Intell. 1, 33 (2007)"},
        {"pso_gen", "generational PSO: each generation evaluated as one parallel batch", 20, 2, 1, true, pso_params(), {},
         "R. Poli, J. Kennedy, T. Blackwell, Particle swarm optimization, Swarm Intell. 1, 33 (2007)"},
        {"sga", "simple genetic algorithm", 20, 2, 1, false,
         {{"cr", 0.9, 0.0, 1.0, false, "crossover probability"},
          {"eta_c", 1.0, 1.0, 100.0, false, "SBX distribution index"},
          {"m", 0.02, 0.0, 1.0, false, "mutation probability per coordinate"},
          {"param_m", 0.02, 0.0, 100.0, false, "gaussian width (fraction of the box) or polynomial index"},
          {"param_s", 2, 1, 1000, true, "tournament size or truncation count"}},
         {{"crossover", "exponential", {"exponential", "binomial", "single", "sbx"}, "crossover operator"},
          {"mutation", "gaussian", {"gaussian", "polynomial", "uniform"}, "mutation operator"},
          {"selection", "tournament", {"tournament", "truncated"}, "selection operator"}},
         "D. E. Goldberg, Genetic Algorithms in Search, Optimization and Machine Learning (Addison-Wesley, 1989)"},
        {"simulated_annealing", "simulated annealing (Corana), one individual", 1, 1, 1, false,
         {{"Ts", 0.05, 1e-300, kBig, false, "starting temperature (a loss in T accepted with 37%)"},
          {"Tf", 5e-4, 1e-300, kBig, false, "final temperature"},
          {"n_T_adj", 0, 0, 1000000, true, "temperature steps per call (0: as many as the budget pays for)"},
          {"n_range_adj", 1, 1, 1000000, true, "range adjustments per temperature"},
          {"bin_size", 1, 1, 1000000, true, "mutations per acceptance-rate estimate"},
          {"start_range", 0.02, 1e-12, 1.0, false, "initial mutation range, a fraction of the box width"}}, {},
         "A. Corana, M. Marchesi, C. Martini, S. Ridella, Minimizing multimodal functions of continuous variables with the simulated annealing algorithm, ACM Trans. Math. Softw. 13, 262 (1987)"},
        {"gaco", "GACO, extended ant colony optimization; each generation one parallel batch", 20, 2, 1, true,
         {{"ker", 0, 0, 100000, true, "solution archive size (0: the population size)"},
          {"q", 1.0, 0.0, kBig, false, "convergence speed (smaller is faster)"},
          {"oracle", 0.0, 0.0, kBig, false, "penalty oracle"},
          {"acc", 0.01, 0.0, kBig, false, "accuracy of the penalty"},
          {"threshold", 1, 1, 1000000, true, "generation from which q = 0.01"},
          {"n_gen_mark", 7, 1, 1000000, true, "convergence speed of the standard deviations"},
          {"focus", 0.0, 0.0, kBig, false, "greediness around the best solutions"}}, {},
         "M. Schlueter, J. A. Egea, J. R. Banga, Extended ant colony optimization for non-convex mixed integer nonlinear programming, Comput. Oper. Res. 36, 2217 (2009)"},
        {"bee_colony", "artificial bee colony (2 evaluations per individual per generation)", 20, 2, 2, false,
         {{"limit", 20, 1, 1000000, true, "trials before a food source is abandoned"}}, {},
         "D. Karaboga, B. Basturk, A powerful and efficient algorithm for numerical function optimization: artificial bee colony (ABC) algorithm, J. Global Optim. 39, 459 (2007)"},
    };
    return list;
}

namespace {

const PagmoAlgorithmInfo* pagmo_info(const std::string& name) {
    for (const PagmoAlgorithmInfo& a : pagmo_algorithms())
        if (a.name == name) return &a;
    throw InputError("optimizer", "unknown pagmo algorithm \"pagmo:" + name + "\" (droptort optimizers lists them)");
}

// pagmo's messages span lines ("function: ... where: ... what: ..."): keep the "what".
std::string pagmo_what(const std::exception& e) {
    std::string m = e.what();
    const auto w = m.find("what: ");
    if (w != std::string::npos) m = m.substr(w + 6);
    m.erase(std::remove(m.begin(), m.end(), '\n'), m.end());
    return m;
}

struct Build {
    const PagmoSettings& s;
    unsigned gen;
    unsigned seed;
    long remaining;
    std::size_t dim;
    int population;
    double p(const char* name) const { return s.params.at(name); }
    unsigned u(const char* name) const { return static_cast<unsigned>(s.params.at(name)); }
    const std::string& c(const char* name) const { return s.choices.at(name); }
};

pagmo::algorithm make_algorithm(const Build& b) {
    const std::string& a = b.s.algorithm;
    if (a == "cmaes")
        return pagmo::algorithm{pagmo::cmaes(b.gen, b.p("cc"), b.p("cs"), b.p("c1"), b.p("cmu"), b.p("sigma0"),
                                             b.p("ftol"), b.p("xtol"), false, b.p("force_bounds") != 0.0, b.seed)};
    if (a == "xnes")
        return pagmo::algorithm{pagmo::xnes(b.gen, b.p("eta_mu"), b.p("eta_sigma"), b.p("eta_b"), b.p("sigma0"),
                                            b.p("ftol"), b.p("xtol"), false, b.p("force_bounds") != 0.0, b.seed)};
    if (a == "sade")
        return pagmo::algorithm{pagmo::sade(b.gen, b.u("variant"), b.u("variant_adptv"), b.p("ftol"), b.p("xtol"), false, b.seed)};
    if (a == "de")
        return pagmo::algorithm{pagmo::de(b.gen, b.p("F"), b.p("CR"), b.u("variant"), b.p("ftol"), b.p("xtol"), b.seed)};
    if (a == "de1220")
        return pagmo::algorithm{pagmo::de1220(b.gen, pagmo::de1220_statics<void>::allowed_variants, b.u("variant_adptv"),
                                              b.p("ftol"), b.p("xtol"), false, b.seed)};
    if (a == "pso")
        return pagmo::algorithm{pagmo::pso(b.gen, b.p("omega"), b.p("eta1"), b.p("eta2"), b.p("max_vel"), b.u("variant"),
                                           b.u("neighb_type"), b.u("neighb_param"), false, b.seed)};
    if (a == "pso_gen") {
        pagmo::pso_gen algo(b.gen, b.p("omega"), b.p("eta1"), b.p("eta2"), b.p("max_vel"), b.u("variant"),
                            b.u("neighb_type"), b.u("neighb_param"), false, b.seed);
        algo.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
        return pagmo::algorithm{algo};
    }
    if (a == "sga")
        return pagmo::algorithm{pagmo::sga(b.gen, b.p("cr"), b.p("eta_c"), b.p("m"), b.p("param_m"), b.u("param_s"),
                                           b.c("crossover"), b.c("mutation"), b.c("selection"), b.seed)};
    if (a == "simulated_annealing") {
        // One call makes n_T_adj * n_range_adj * bin_size * dim evaluations: size it to the budget.
        const long per_step = static_cast<long>(b.u("n_range_adj")) * b.u("bin_size") * static_cast<long>(b.dim);
        const unsigned steps = b.u("n_T_adj") > 0 ? b.u("n_T_adj")
                                                  : static_cast<unsigned>(std::clamp(b.remaining / std::max(1L, per_step), 1L, 1000000L));
        return pagmo::algorithm{pagmo::simulated_annealing(b.p("Ts"), b.p("Tf"), steps, b.u("n_range_adj"), b.u("bin_size"),
                                                           b.p("start_range"), b.seed)};
    }
    if (a == "gaco") {
        const unsigned ker = b.u("ker") > 0 ? b.u("ker") : static_cast<unsigned>(b.population);
        // The threshold must lie in [1, gen]; gen is what the remaining budget pays for.
        pagmo::gaco algo(b.gen, ker, b.p("q"), b.p("oracle"), b.p("acc"), std::min(b.u("threshold"), b.gen),
                         b.u("n_gen_mark"), 2000000000u, 2000000000u, b.p("focus"), false, b.seed);
        algo.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
        return pagmo::algorithm{algo};
    }
    if (a == "bee_colony") return pagmo::algorithm{pagmo::bee_colony(b.gen, b.u("limit"), b.seed)};
    throw InputError("optimizer", "unknown pagmo algorithm \"pagmo:" + a + "\"");
}

unsigned seed32(RandomStream& rng) { return static_cast<unsigned>(rng.next_u64() >> 32); }

}  // namespace

namespace {

SettingsTable<PagmoSettings> build_pagmo_table(const PagmoAlgorithmInfo& info) {
    using S = PagmoSettings;
    SettingsTable<S> t;
    const std::string pop_doc = "population size (0: the algorithm's default, " + std::to_string(info.population) +
                                "; at least " + std::to_string(info.min_population) + ")";
    t.entry({"population", SettingType::integer, {}, "an integer in [0, 100000]", pop_doc, ""},
            [](const S& s) { return nlohmann::json(s.population); },
            [](S& s, const nlohmann::json& v, const std::string& path) {
                s.population = static_cast<int>(json_integer(v, path, 0, 100000));
            });
    t.choice("init", &S::init, {"start", "uniform"},
             "the first population: start, the start layout and perturbations of it; uniform, in the box");
    t.real("init_spread", &S::init_spread, closed(0.0, 1.0),
           "init start: each coordinate + U(-init_spread, init_spread) x its box width");
    t.integer("islands", &S::islands, 1, 1024, "independent populations in parallel, each an equal share of the budget");
    for (const PagmoParam& p : info.params) {
        const Range r = p.hi >= kBig ? at_least(p.lo) : closed(p.lo, p.hi);
        t.entry({p.name, p.integer ? SettingType::integer : SettingType::real, {}, range_text(r, p.integer), p.help, ""},
                [p](const S& s) {
                    const auto it = s.params.find(p.name);
                    const double v = it == s.params.end() ? p.value : it->second;
                    return p.integer ? nlohmann::json(static_cast<long>(v)) : nlohmann::json(v);
                },
                [p, r](S& s, const nlohmann::json& v, const std::string& path) {
                    double x;
                    if (p.integer) {
                        x = static_cast<double>(json_integer(v, path, static_cast<long>(p.lo), static_cast<long>(p.hi)));
                    } else {
                        x = json_double(v, path);
                        if (!in_range(x, r))
                            throw InputError(path, "must be " + range_text(r, false) + " (got " + number_text(x) + "; " + p.help + ")");
                    }
                    s.params[p.name] = x;
                });
    }
    for (const PagmoChoice& c : info.choices) {
        t.entry({c.name, SettingType::choice, {}, "one of " + name_list(c.allowed), c.help, ""},
                [c](const S& s) {
                    const auto it = s.choices.find(c.name);
                    return nlohmann::json(it == s.choices.end() ? c.value : it->second);
                },
                [c](S& s, const nlohmann::json& v, const std::string& path) {
                    if (!v.is_string()) throw InputError(path, std::string("must be a string (got ") + v.type_name() + ")");
                    const std::string x = v.get<std::string>();
                    if (std::find(c.allowed.begin(), c.allowed.end(), x) == c.allowed.end())
                        throw InputError(path, "must be one of " + name_list(c.allowed) + " (got \"" + x + "\")" +
                                                   did_you_mean(x, c.allowed));
                    s.choices[c.name] = x;
                });
    }
    return t;
}

// The constructor's own rules (the population's minimum, combinations pagmo refuses) under
// the settings' path.
InputError under(const InputError& e, const std::string& path) {
    if (e.field() == "optimizer") return e;
    if (e.field() == "optimizer_settings" || e.field().empty()) return e.renamed(path);
    return e.renamed(path.empty() ? e.field() : path + "." + e.field());
}

}  // namespace

const SettingsTable<PagmoSettings>& pagmo_table(const std::string& algorithm) {
    static const std::vector<SettingsTable<PagmoSettings>> tables = [] {
        std::vector<SettingsTable<PagmoSettings>> v;
        for (const PagmoAlgorithmInfo& a : pagmo_algorithms()) v.push_back(build_pagmo_table(a));
        return v;
    }();
    const PagmoAlgorithmInfo* info = pagmo_info(algorithm);
    return tables[static_cast<std::size_t>(info - pagmo_algorithms().data())];
}

std::vector<OptimizerSpec> pagmo_specs() {
    std::vector<OptimizerSpec> v;
    for (const PagmoAlgorithmInfo& a : pagmo_algorithms()) {
        PagmoSettings defaults;
        defaults.algorithm = a.name;
        defaults.population = a.population;
        const std::string name = a.name;
        v.push_back({"pagmo:" + a.name, "pagmo", "pagmo " + a.description,
                     "pagmo2's " + a.name + ": " + a.description +
                         ". pagmo counts in generations, droptort in evaluations: each evolve() call gets the "
                         "generations the remaining budget pays for, and an algorithm that stops on its own "
                         "tolerances is restarted around the best layout, so it spends the same budget as every "
                         "optimizer." +
                         (a.batch ? " Each generation is evaluated as one parallel batch." : ""),
                     a.reference, [defaults] { return pagmo_table(defaults.algorithm).info(defaults); },
                     [name](const nlohmann::json& j, const std::string& path) -> std::unique_ptr<Optimizer> {
                         PagmoSettings s;
                         s.algorithm = name;
                         s = pagmo_table(name).parse(j, path, s);
                         try {
                             return std::make_unique<PagmoOptimizer>(std::move(s));
                         } catch (const InputError& e) {
                             throw under(e, path);
                         }
                     }});
    }
    return v;
}

PagmoOptimizer::PagmoOptimizer(PagmoSettings s) : s_(std::move(s)), info_(pagmo_info(s_.algorithm)) {
    if (s_.population == 0) s_.population = info_->population;
    if (s_.population < info_->min_population || s_.population > 100000)
        throw InputError("population", "must be an integer in [" + std::to_string(info_->min_population) +
                                           ", 100000] for pagmo:" + s_.algorithm + " (0: its default " +
                                           std::to_string(info_->population) + ")");
    if (s_.init != "start" && s_.init != "uniform") throw InputError("init", "must be \"start\" or \"uniform\" (got \"" + s_.init + "\")");
    if (!(s_.init_spread >= 0.0 && s_.init_spread <= 1.0)) throw InputError("init_spread", "must be in [0, 1] (a fraction of the box width)");
    if (s_.islands < 1 || s_.islands > 1024) throw InputError("islands", "must be an integer in [1, 1024]");
    for (const PagmoParam& p : info_->params) s_.params.try_emplace(p.name, p.value);
    for (const PagmoChoice& c : info_->choices) s_.choices.try_emplace(c.name, c.value);
    if (s_.algorithm == "gaco" && s_.params["ker"] > s_.population)
        throw InputError("ker", "must be at most the population (" + std::to_string(s_.population) + "; 0: equal to it)");
    // Combinations pagmo itself refuses (say Tf > Ts, or sga's polynomial index below 1)
    // are input errors, found now rather than in the middle of a run.
    try {
        make_algorithm(Build{s_, 1u, 0u, 1000, 2, s_.population});
    } catch (const std::invalid_argument& e) {
        throw InputError("optimizer_settings", "pagmo:" + s_.algorithm + " refuses them: " + pagmo_what(e));
    }
}

void PagmoOptimizer::run_island(Evaluator& ev, std::uint64_t seed, int island) const {
    const SearchSpace& space = ev.space();
    const std::size_t n = space.size();
    const auto pop_size = static_cast<std::size_t>(s_.population);
    RandomStream rng(seed, 0x7061676d6f000000ull + static_cast<std::uint64_t>(island));
    auto around = [&](const std::vector<double>& centre) {
        std::vector<double> x = centre;
        for (std::size_t c = 0; c < n; ++c) {
            const double w = space.upper[c] - space.lower[c];
            x[c] = std::clamp(x[c] + w * rng.uniform(-s_.init_spread, s_.init_spread), space.lower[c], space.upper[c]);
        }
        return x;
    };
    pagmo::problem prob{PagmoProblem(&ev)};
    // Island 0 evaluates the start layout first, as every search does (evaluation 1).
    std::optional<Evaluation> start;
    if (island == 0) start = ev.evaluate_start();
    for (int attempt = 0; !ev.stopped(); ++attempt) {
        const long before = ev.count();
        // The initial population, evaluated as one parallel batch. Restarts (after pagmo
        // stopped on its own tolerances) begin around the best layout found so far.
        std::vector<std::vector<double>> xs;
        const bool uniform = attempt == 0 && s_.init == "uniform";
        const std::vector<double>& centre = ev.best() ? ev.best()->layout : space.start;
        const bool keep_start = attempt == 0 && !uniform && start;
        for (std::size_t i = keep_start ? 1 : 0; i < pop_size; ++i) {
            if (uniform) {
                std::vector<double> x(n);
                for (std::size_t c = 0; c < n; ++c) x[c] = rng.uniform(space.lower[c], space.upper[c]);
                xs.push_back(std::move(x));
            } else {
                xs.push_back(around(attempt == 0 ? space.start : centre));
            }
        }
        const auto results = ev.evaluate(xs);
        pagmo::population pop(prob, 0u, seed32(rng));
        if (keep_start) pop.push_back(space.start, {PagmoProblem::minimised(*start)});
        for (std::size_t i = 0; i < xs.size(); ++i)
            if (results[i]) pop.push_back(xs[i], {PagmoProblem::minimised(*results[i])});
        if (pop.size() < pop_size) break;  // the budget ended within the first population
        const long per_gen = static_cast<long>(pop_size) * info_->evals_per_individual_per_generation;
        const long gens = std::clamp((ev.remaining() + per_gen - 1) / per_gen, 1L, 100000000L);
        pagmo::algorithm algo = make_algorithm(Build{s_, static_cast<unsigned>(gens), seed32(rng), ev.remaining(), n, s_.population});
        try {
            algo.evolve(pop);
        } catch (const PagmoBudgetReached&) {
            break;
        } catch (const std::invalid_argument& e) {
            throw InputError("optimizer_settings", "pagmo:" + s_.algorithm + " refuses this problem: " + pagmo_what(e));
        }
        if (ev.count() == before) break;  // nothing new: do not spin
    }
}

void PagmoOptimizer::run(Evaluator& ev, std::uint64_t seed) {
    if (s_.islands == 1) run_island(ev, seed, 0);  // no child: the trace streams as it goes
    else run_multi_start(ev, s_.islands, [&](Evaluator& child, int k) { run_island(child, seed, k); });
}

}  // namespace droptort
