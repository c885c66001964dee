#include "search/nlopt_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <exception>

#include "core/input_error.hpp"
#include "core/random_stream.hpp"
#include "search/multi_start.hpp"

namespace droptort {

const std::vector<NloptAlgorithmInfo>& nlopt_algorithms() {
    const std::string powell = "M. J. D. Powell, ";
    const std::string direct = "D. R. Jones, C. D. Perttunen, B. E. Stuckman, Lipschitzian optimization without the "
                               "Lipschitz constant, J. Optim. Theory Appl. 79, 157 (1993)";
    const std::string direct_l = "J. M. Gablonsky, C. T. Kelley, A locally-biased form of the DIRECT algorithm, "
                                 "J. Global Optim. 21, 27 (2001)";
    const std::string auglag = "A. R. Conn, N. I. M. Gould, P. L. Toint, A globally convergent augmented Lagrangian "
                               "algorithm, SIAM J. Numer. Anal. 28, 545 (1991); E. G. Birgin, J. M. Martinez, "
                               "Optim. Methods Softw. 23, 177 (2008)";
    const std::string mlsl = "A. H. G. Rinnooy Kan, G. T. Timmer, Stochastic global optimization methods, "
                             "Math. Programming 39, 27 (1987)";
    static const std::vector<NloptAlgorithmInfo> list = {
        {"LN_COBYLA", "local, linear approximations; porosity constraint native", true, false, false,
         powell + "A direct search optimization method that models the objective and constraint functions by linear "
                  "interpolation, in Advances in Optimization and Numerical Analysis, 51 (Kluwer, 1994)"},
        {"LN_BOBYQA", "local, quadratic model within bounds", false, false, false,
         powell + "The BOBYQA algorithm for bound constrained optimization without derivatives, Cambridge NA Report "
                  "NA2009/06 (2009)"},
        {"LN_NEWUOA", "local, quadratic model (no bounds: the objective wraps and reflects)", false, false, false,
         powell + "The NEWUOA software for unconstrained optimization without derivatives, in Large-Scale Nonlinear "
                  "Optimization, 255 (Springer, 2006)"},
        {"LN_NEWUOA_BOUND", "local, quadratic model within bounds", false, false, false,
         powell + "The NEWUOA software for unconstrained optimization without derivatives (2006), with bounds"},
        {"LN_PRAXIS", "local, principal-axis method", false, false, false,
         "R. P. Brent, Algorithms for Minimization without Derivatives (Prentice-Hall, 1972)"},
        {"LN_NELDERMEAD", "local, Nelder-Mead simplex", false, false, false,
         "J. A. Nelder, R. Mead, A simplex method for function minimization, Computer Journal 7, 308 (1965)"},
        {"LN_SBPLX", "local, subplex (Nelder-Mead on subspaces)", false, false, false,
         "T. Rowan, Functional Stability Analysis of Numerical Algorithms, PhD thesis, University of Texas at Austin (1990)"},
        {"LN_AUGLAG", "augmented Lagrangian around a local method; porosity constraint native", true, true, false, auglag},
        {"AUGLAG", "augmented Lagrangian around a subsidiary method; porosity constraint native", true, true, false, auglag},
        {"GN_DIRECT", "global, dividing rectangles", false, false, false, direct},
        {"GN_DIRECT_L", "global, locally biased dividing rectangles", false, false, false, direct_l},
        {"GN_DIRECT_L_RAND", "global, locally biased randomized DIRECT", false, false, false, direct_l},
        {"GN_DIRECT_NOSCAL", "global, DIRECT without rescaling", false, false, false, direct},
        {"GN_DIRECT_L_NOSCAL", "global, DIRECT-L without rescaling", false, false, false, direct_l},
        {"GN_DIRECT_L_RAND_NOSCAL", "global, randomized DIRECT-L without rescaling", false, false, false, direct_l},
        {"GN_ORIG_DIRECT", "global, original DIRECT; porosity constraint native", true, false, false, direct},
        {"GN_ORIG_DIRECT_L", "global, original DIRECT-L; porosity constraint native", true, false, false, direct_l},
        {"GN_CRS2_LM", "global, controlled random search with local mutation", false, false, true,
         "P. Kaelo, M. M. Ali, Some variants of the controlled random search algorithm for global optimization, "
         "J. Optim. Theory Appl. 130, 253 (2006)"},
        {"GN_ISRES", "global, improved stochastic ranking evolution; porosity constraint native", true, false, true,
         "T. P. Runarsson, X. Yao, Search biases in constrained evolutionary optimization, IEEE Trans. Syst. Man "
         "Cybern. C 35, 233 (2005)"},
        {"GN_ESCH", "global, evolutionary (ESCH)", false, false, true,
         "C. H. da Silva Santos et al., Designing novel photonic devices by bio-inspired computing, IEEE Photonics "
         "Technol. Lett. 22, 1177 (2010)"},
        {"GN_MLSL", "global, multi-level single linkage around a local method", false, true, true, mlsl},
        {"GN_MLSL_LDS", "global, MLSL with low-discrepancy starts around a local method", false, true, true,
         mlsl + "; S. Kucherenko, Y. Sytsko, Comput. Optim. Appl. 30, 297 (2005)"},
    };
    return list;
}

namespace {

nlopt::algorithm algorithm_of(const std::string& name) {
    static const std::pair<const char*, nlopt::algorithm> table[] = {
        {"LN_COBYLA", nlopt::LN_COBYLA},
        {"LN_BOBYQA", nlopt::LN_BOBYQA},
        {"LN_NEWUOA", nlopt::LN_NEWUOA},
        {"LN_NEWUOA_BOUND", nlopt::LN_NEWUOA_BOUND},
        {"LN_PRAXIS", nlopt::LN_PRAXIS},
        {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
        {"LN_SBPLX", nlopt::LN_SBPLX},
        {"LN_AUGLAG", nlopt::LN_AUGLAG},
        {"AUGLAG", nlopt::AUGLAG},
        {"GN_DIRECT", nlopt::GN_DIRECT},
        {"GN_DIRECT_L", nlopt::GN_DIRECT_L},
        {"GN_DIRECT_L_RAND", nlopt::GN_DIRECT_L_RAND},
        {"GN_DIRECT_NOSCAL", nlopt::GN_DIRECT_NOSCAL},
        {"GN_DIRECT_L_NOSCAL", nlopt::GN_DIRECT_L_NOSCAL},
        {"GN_DIRECT_L_RAND_NOSCAL", nlopt::GN_DIRECT_L_RAND_NOSCAL},
        {"GN_ORIG_DIRECT", nlopt::GN_ORIG_DIRECT},
        {"GN_ORIG_DIRECT_L", nlopt::GN_ORIG_DIRECT_L},
        {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
        {"GN_ISRES", nlopt::GN_ISRES},
        {"GN_ESCH", nlopt::GN_ESCH},
        {"GN_MLSL", nlopt::GN_MLSL},
        {"GN_MLSL_LDS", nlopt::GN_MLSL_LDS},
    };
    for (const auto& [n, a] : table)
        if (name == n) return a;
    throw InputError("algorithm", "unknown NLopt algorithm \"" + name + "\" (see droptort optimizers)");
}

const NloptAlgorithmInfo* info_of(const std::string& name) {
    for (const NloptAlgorithmInfo& i : nlopt_algorithms())
        if (i.name == name) return &i;
    throw InputError("optimizer", "unknown NLopt algorithm \"nlopt:" + name + "\" (see droptort optimizers)");
}

// One NLopt run against its own evaluator; everything it touches is its own.
struct Run {
    Evaluator& ev;
    std::exception_ptr error;
    bool budget_stop = false;
};

double objective_cb(unsigned n, const double* x, double* /*grad*/, void* data) {
    auto* run = static_cast<Run*>(data);
    try {
        const auto e = run->ev.evaluate(std::vector<double>(x, x + n));
        if (!e) {
            run->budget_stop = true;
            throw nlopt::forced_stop();
        }
        return e->fitness;
    } catch (const nlopt::forced_stop&) {
        throw;
    } catch (...) {
        // NLopt would collapse this into a generic failure: keep it and stop the run.
        run->error = std::current_exception();
        throw nlopt::forced_stop();
    }
}

double constraint_cb(unsigned n, const double* x, double* /*grad*/, void* data) {
    auto* run = static_cast<Run*>(data);
    try {
        return run->ev.objective().constraint(std::span<const double>(x, n));
    } catch (...) {
        run->error = std::current_exception();
        throw nlopt::forced_stop();
    }
}

}  // namespace

namespace {

std::vector<std::string> subsidiary_algorithms() {
    std::vector<std::string> v;
    for (const NloptAlgorithmInfo& a : nlopt_algorithms())
        if (a.name.rfind("LN_", 0) == 0 && !a.needs_local) v.push_back(a.name);
    return v;
}

bool takes_local(const NloptSettings& s) { return info_of(s.algorithm)->needs_local; }
bool takes_population(const NloptSettings& s) { return info_of(s.algorithm)->population; }

}  // namespace

const SettingsTable<NloptSettings>& nlopt_table() {
    using S = NloptSettings;
    static const SettingsTable<S> table = [] {
        SettingsTable<S> t;
        t.integer("starts", &S::starts, 1, 1024,
                  "independent runs in parallel, each with an equal share of the budget (multi-start)");
        t.real("initial_step", &S::initial_step, open_closed(0.0, 1.0), "a local method's first step per coordinate");
        t.real("start_spread", &S::start_spread, closed(0.0, 1.0),
               "runs after the first start at the start layout + U(-spread, spread) per coordinate");
        t.choice("local_algorithm", &S::local_algorithm, subsidiary_algorithms(), "the subsidiary local method")
            .applies_when(takes_local, "an algorithm with a subsidiary (AUGLAG, LN_AUGLAG, GN_MLSL, GN_MLSL_LDS)");
        t.integer("local_evaluations", &S::local_evaluations, 0, 1000000000,
                  "the subsidiary's budget per local run (0: 10 x the dimension)")
            .applies_when(takes_local, "an algorithm with a subsidiary (AUGLAG, LN_AUGLAG, GN_MLSL, GN_MLSL_LDS)");
        t.integer("population", &S::population, 0, 1000000, "population size (0: NLopt's default)")
            .applies_when(takes_population, "a population method (GN_CRS2_LM, GN_ISRES, GN_ESCH, GN_MLSL, GN_MLSL_LDS)");
        return t;
    }();
    return table;
}

std::vector<OptimizerSpec> nlopt_specs() {
    std::vector<OptimizerSpec> v;
    for (const NloptAlgorithmInfo& a : nlopt_algorithms()) {
        NloptSettings defaults;
        defaults.algorithm = a.name;
        v.push_back({"nlopt:" + a.name, "nlopt", "NLopt " + a.description,
                     "NLopt's " + a.name + ": " + a.description +
                         ". An NLopt run that stops on its own before the budget is restarted from its best layout "
                         "(perturbed by start_spread), so it spends the same budget as every optimizer; the evaluator "
                         "keeps the best so far (COBYLA may return its last point)." +
                         (a.native_constraint ? " The porosity constraint is passed to NLopt as a native inequality "
                                                "constraint, computed exactly without simulation."
                                              : " An infeasible layout is rejected or penalised as the objective says."),
                     a.reference, [defaults] { return nlopt_table().info(defaults); },
                     [defaults](const nlohmann::json& j, const std::string& path) -> std::unique_ptr<Optimizer> {
                         return std::make_unique<NloptOptimizer>(nlopt_table().parse(j, path, defaults));
                     }});
    }
    return v;
}

NloptOptimizer::NloptOptimizer(NloptSettings s) : s_(std::move(s)), info_(info_of(s_.algorithm)) {
    (void)nlopt_table().parse(nlopt_table().to_json(s_), "", s_);  // the table's ranges, for settings made in code
}

void NloptOptimizer::run(Evaluator& ev, std::uint64_t seed) {
    const SearchSpace& space = ev.space();
    const unsigned n = static_cast<unsigned>(space.size());
    run_multi_start(ev, s_.starts, [&](Evaluator& child, int k) {
        std::exception_ptr error;
        RandomStream rng(seed, 0x6e6c6f7074ull + static_cast<std::uint64_t>(k));
        auto perturbed = [&](std::vector<double> x) {
            for (std::size_t c = 0; c < n; ++c)
                x[c] = std::clamp(x[c] + rng.uniform(-s_.start_spread, s_.start_spread), space.lower[c], space.upper[c]);
            return x;
        };
        // NLopt's generator is per thread: seed it here, in the thread that runs this start.
        nlopt::srand(static_cast<unsigned long>(seed * 1000003ull + static_cast<std::uint64_t>(k)));
        std::vector<double> x = k == 0 ? space.start : perturbed(space.start);
        // An algorithm that stops on its own before the budget is restarted from its best
        // layout, perturbed, so every optimizer spends the same budget.
        for (int attempt = 0; !child.stopped(); ++attempt) {
            const long before = child.count();
            nlopt::opt opt(algorithm_of(s_.algorithm), n);
            opt.set_lower_bounds(space.lower);
            opt.set_upper_bounds(space.upper);
            Run run{child, nullptr, false};
            opt.set_max_objective(objective_cb, &run);
            if (info_->native_constraint) opt.add_inequality_constraint(constraint_cb, &run, 0.0);
            opt.set_maxeval(static_cast<int>(std::min<long>(child.remaining(), 2000000000L)));
            opt.set_initial_step(s_.initial_step);
            if (s_.population > 0) opt.set_population(static_cast<unsigned>(s_.population));
            if (info_->needs_local) {
                nlopt::opt local(algorithm_of(s_.local_algorithm), n);
                local.set_initial_step(s_.initial_step);
                local.set_maxeval(static_cast<int>(s_.local_evaluations > 0 ? s_.local_evaluations : 10L * n));
                local.set_xtol_rel(1e-6);
                opt.set_local_optimizer(local);
            }
            double f = 0.0;
            try {
                opt.optimize(x, f);
            } catch (const nlopt::forced_stop&) {
            } catch (const nlopt::roundoff_limited&) {
            } catch (const std::exception&) {
                // Invalid arguments or a failure that was not ours: report it unless the run
                // had simply reached its budget.
                if (!run.budget_stop && !run.error) error = std::current_exception();
            }
            if (run.error) error = run.error;
            if (error || child.count() == before) break;
            x = perturbed(child.best() ? child.best()->layout : space.start);
        }
        if (error) std::rethrow_exception(error);
    });
}

}  // namespace droptort
