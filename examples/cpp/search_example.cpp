// A search from C++ through droptort's library: the default search, shortened, and an optimizer
// of this program's own registered beside droptort's and run by name under the same evaluator
// (budget, trace, held-out report).
#include <cstdio>
#include <memory>

#include <droptort/core/random_stream.hpp>
#include <droptort/search/registry.hpp>
#include <droptort/search/search_session.hpp>

namespace {

// One grain at a time: a random grain moved by a random step, accepted if it raises the fitness.
class OneGrainSteps final : public droptort::Optimizer {
public:
    void run(droptort::Evaluator& ev, std::uint64_t seed) override {
        auto best = ev.evaluate_start();
        if (!best) return;
        std::vector<double> x = ev.space().start;
        for (std::uint64_t it = 0; !ev.stopped(); ++it) {
            droptort::RandomStream rng(seed, it);  // a stream per iteration: the same moves on any thread count
            std::vector<double> y = x;
            const std::size_t g = 2 * rng.below(x.size() / 2);
            y[g] += rng.uniform(-0.05, 0.05);
            y[g + 1] += rng.uniform(-0.05, 0.05);
            const auto e = ev.evaluate(y);
            if (e && e->feasible && e->fitness > best->fitness) {
                x = y;
                best = e;
            }
        }
    }
    std::string name() const override { return "one-grain"; }
    nlohmann::json settings() const override { return nlohmann::json::object(); }
};

void report(const char* what, const droptort::SearchOutcome& o) {
    const droptort::RobustnessLevel* eps = o.level("1e-3");
    const droptort::RobustnessLevel* inlet = o.level("inlet");
    std::printf("%s: %ld evaluations (%s), best value %.4f; held out: T %.4f at eps 1e-3 (stuck %.0f%%), "
                "%.4f across the inlet (stuck %.0f%%)\n",
                what, o.evaluations, o.stop_reason.c_str(), o.best ? o.best->e.value : 0.0, eps->mean,
                100.0 * eps->stuck_fraction, inlet->mean, 100.0 * inlet->stuck_fraction);
}

}  // namespace

int main() {
    droptort::register_optimizer({"one-grain", "example", "one grain moved at a time, accepted if better",
                                  "An example plug-in.", "", nullptr,
                                  [](const nlohmann::json&, const std::string&) -> std::unique_ptr<droptort::Optimizer> {
                                      return std::make_unique<OneGrainSteps>();
                                  }});
    droptort::SearchConfig c;  // the default search ...
    c.evaluations = 120;       // ... shortened for an example
    c.objective.starts = 4;
    c.objective.inlet_starts = 4;
    c.robustness.starts = 10;
    c.optimizer_settings = {{"samples", 40}, {"elites", 1}, {"refine", 40}};
    droptort::SearchSession ramp(c, droptort::default_medium());
    report("ramp-search", ramp.run());

    c.optimizer = "one-grain";  // the plug-in, by name
    c.optimizer_settings = nlohmann::json::object();
    droptort::SearchSession mine(c, droptort::default_medium());
    report("one-grain", mine.run());
    return 0;
}
