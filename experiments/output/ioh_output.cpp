#include "experiments/output/ioh_output.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace droptort {

namespace {

// Names go into quoted header values and file names: keep them to a safe alphabet.
std::string safe(const std::string& s) {
    std::string o;
    for (char ch : s) {
        const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                        (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.' ||
                        ch == '+';
        o += ok ? ch : '_';
    }
    return o.empty() ? "_" : o;
}

std::string num(double v) {
    if (!std::isfinite(v))
        return "NaN";  // R reads "NaN" as a number; only "current f(x)" can be one
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

}  // namespace

std::vector<IohFile> ioh_files(const CompareConfig& c, const std::vector<RunResult>& results) {
    // (optimizer, function) -> dimension -> runs in run-id order
    std::map<std::pair<int, int>, std::map<std::size_t, std::vector<const RunResult*>>> groups;
    std::map<int, RunKey> function_key;
    for (const RunKey& k : compare_runs(c)) {
        const RunResult& r = results.at(static_cast<std::size_t>(k.run));
        const int f = k.objective * c.instances + k.instance + 1;
        function_key.emplace(f, k);
        groups[{k.optimizer, f}][r.best_layout.size()].push_back(&r);
    }
    auto func_name = [&](int f) {
        const RunKey& k = function_key.at(f);
        return safe(c.objectives[static_cast<std::size_t>(k.objective)].label) + "-instance-" +
               std::to_string(k.instance);
    };

    std::vector<IohFile> files;
    std::map<std::pair<int, int>, std::string> info;  // (optimizer, function) -> .info text
    for (const auto& [key, by_dim] : groups) {
        const auto& [opt, f] = key;
        const CompareOptimizer& o = c.optimizers[static_cast<std::size_t>(opt)];
        const std::string alg = safe(o.label);
        std::string& text = info[key];
        for (const auto& [dim, runs] : by_dim) {
            const std::string dat = "data_f" + std::to_string(f) + "/IOHprofiler_f" +
                                    std::to_string(f) + "_DIM" + std::to_string(dim) + "_i1.dat";
            std::ostringstream d, line3;
            line3 << dat;
            for (const RunResult* r : runs) {
                // A block per run: a separation line, then the evaluations that raised the best so
                // far; it must end with the run's last evaluation. Rows before the first feasible
                // evaluation have no best-so-far and are left out.
                d << "\"function evaluation\" \"current f(x)\" \"best-so-far f(x)\"\n";
                long last = 0;
                double best = NAN;
                for (const TracePoint& p : r->trace) {
                    if (!std::isfinite(p.best)) continue;
                    d << p.evaluation << ' ' << num(p.value) << ' ' << num(p.best) << '\n';
                    last = p.evaluation;
                    best = p.best;
                }
                if (std::isfinite(r->best_value) &&
                    (last != r->evaluations || !(best == r->best_value)))
                    d << r->evaluations << " NaN " << num(r->best_value) << '\n';
                line3 << ", 1:" << r->evaluations << '|' << num(r->best_value);
            }
            files.push_back({alg + "/" + dat, d.str()});
            const RunKey& k = function_key.at(f);
            text += "suite = \"droptort\", funcId = " + std::to_string(f) + ", funcName = \"" +
                    func_name(f) + "\", DIM = " + std::to_string(dim) +
                    ", maximization = \"T\", algId = \"" + alg + "\", algInfo = \"" + safe(o.name) +
                    "\"\n";
            text += "% droptort compare: objective " +
                    safe(c.objectives[static_cast<std::size_t>(k.objective)].label) +
                    ", media instance " + std::to_string(k.instance) + ", " +
                    std::to_string(runs.size()) + " runs (seeds) of " +
                    std::to_string(c.evaluations) + " evaluations; f(x) = objective value\n";
            text += line3.str() + "\n";
        }
    }
    for (const auto& [key, text] : info)
        files.push_back({safe(c.optimizers[static_cast<std::size_t>(key.first)].label) +
                             "/IOHprofiler_f" + std::to_string(key.second) + "_i1.info",
                         text});
    std::string map = "funcId,funcName,objective,instance\n";
    for (const auto& [f, k] : function_key)
        map += std::to_string(f) + "," + func_name(f) + "," +
               c.objectives[static_cast<std::size_t>(k.objective)].label + "," +
               std::to_string(k.instance) + "\n";
    files.push_back({"functions.csv", map});
    return files;
}

}  // namespace droptort
