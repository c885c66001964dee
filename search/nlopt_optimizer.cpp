#include "search/nlopt_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <exception>

#include "core/input_error.hpp"
#include "core/random_stream.hpp"
#include "search/multi_start.hpp"

namespace droptort {

const std::vector<NloptAlgorithmInfo>& nlopt_algorithms() {
    static const std::vector<NloptAlgorithmInfo> list = {
        {"LN_COBYLA", "local, linear approximations; porosity constraint native", true, false},
        {"LN_BOBYQA", "local, quadratic model within bounds", false, false},
        {"LN_NEWUOA", "local, quadratic model (no bounds: the objective wraps and reflects)", false, false},
        {"LN_NEWUOA_BOUND", "local, quadratic model within bounds", false, false},
        {"LN_PRAXIS", "local, principal-axis method", false, false},
        {"LN_NELDERMEAD", "local, Nelder-Mead simplex", false, false},
        {"LN_SBPLX", "local, subplex (Nelder-Mead on subspaces)", false, false},
        {"LN_AUGLAG", "augmented Lagrangian around a local method; porosity constraint native", true, true},
        {"AUGLAG", "augmented Lagrangian around a subsidiary method; porosity constraint native", true, true},
        {"GN_DIRECT", "global, dividing rectangles", false, false},
        {"GN_DIRECT_L", "global, locally biased dividing rectangles", false, false},
        {"GN_DIRECT_L_RAND", "global, locally biased randomized DIRECT", false, false},
        {"GN_DIRECT_NOSCAL", "global, DIRECT without rescaling", false, false},
        {"GN_DIRECT_L_NOSCAL", "global, DIRECT-L without rescaling", false, false},
        {"GN_DIRECT_L_RAND_NOSCAL", "global, randomized DIRECT-L without rescaling", false, false},
        {"GN_ORIG_DIRECT", "global, original DIRECT; porosity constraint native", true, false},
        {"GN_ORIG_DIRECT_L", "global, original DIRECT-L; porosity constraint native", true, false},
        {"GN_CRS2_LM", "global, controlled random search with local mutation", false, false},
        {"GN_ISRES", "global, improved stochastic ranking evolution; porosity constraint native", true, false},
        {"GN_ESCH", "global, evolutionary (ESCH)", false, false},
        {"GN_MLSL", "global, multi-level single linkage around a local method", false, true},
        {"GN_MLSL_LDS", "global, MLSL with low-discrepancy starts around a local method", false, true},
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

NloptOptimizer::NloptOptimizer(NloptSettings s) : s_(std::move(s)), info_(info_of(s_.algorithm)) {
    if (s_.starts < 1 || s_.starts > 1024) throw InputError("starts", "must be an integer in [1, 1024]");
    if (!(s_.initial_step > 0.0 && s_.initial_step <= 1.0)) throw InputError("initial_step", "must be in (0, 1]");
    if (!(s_.start_spread >= 0.0 && s_.start_spread <= 1.0)) throw InputError("start_spread", "must be in [0, 1]");
    if (s_.local_evaluations < 0) throw InputError("local_evaluations", "must be >= 0");
    if (s_.population < 0) throw InputError("population", "must be >= 0");
    if (info_->needs_local) {
        const NloptAlgorithmInfo* local = info_of(s_.local_algorithm);
        if (local->name.rfind("LN_", 0) != 0 || local->needs_local)
            throw InputError("local_algorithm", "must be a local LN_ algorithm without subsidiary (got \"" +
                                                    s_.local_algorithm + "\")");
    }
}

nlohmann::json NloptOptimizer::settings() const {
    return {{"starts", s_.starts},
            {"initial_step", s_.initial_step},
            {"start_spread", s_.start_spread},
            {"local_algorithm", s_.local_algorithm},
            {"local_evaluations", s_.local_evaluations},
            {"population", s_.population},
            {"native_constraint", info_->native_constraint}};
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
