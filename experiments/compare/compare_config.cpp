#include "experiments/compare/compare_config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "search/search_config.hpp"
#include "search/registry.hpp"

namespace droptort {

namespace {

// Labels name CSV fields and picture files: keep them plain.
void check_label(const std::string& s, const std::string& field) {
    const bool ok = !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) ||
               std::string("_.:+=-").find(ch) != std::string::npos;
    });
    require(ok, field, "1-64 characters of letters, digits and _.:+=- (got \"" + s + "\")");
}

// An object without the keys the compare config adds to a registry's or objective's own.
nlohmann::json without(const nlohmann::json& j, std::initializer_list<const char*> keys) {
    nlohmann::json out = j;
    for (const char* k : keys) out.erase(k);
    return out;
}

std::vector<CompareOptimizer> default_optimizers() {
    return {{"local-search", "local-search", nlohmann::json::object(), {}},
            {"random-search", "random-search", nlohmann::json::object(), {}}};
}

std::vector<CompareObjective> default_objectives() {
    CompareObjective single, robust;
    single.label = single.settings.kind = "single";
    robust.label = "robust";
    return {single, robust};
}

CompareOptimizer optimizer_from_json(const nlohmann::json& j, const std::string& path) {
    JsonObject o(j, path);
    CompareOptimizer a;
    if (!o.need("name").is_string()) throw InputError(o.path_of("name"), "must be a string");
    o.get("name", a.name);
    a.label = a.name;
    o.get("label", a.label);
    check_label(a.label, o.path_of("label"));
    if (const nlohmann::json* s = o.raw("settings")) {
        if (!s->is_object()) throw InputError(o.path_of("settings"), "must be an object");
        a.settings = *s;
    }
    if (const nlohmann::json* e = o.raw("encoding")) a.encoding = encoding_settings_from_json(*e, o.path_of("encoding"));
    o.finish();
    try {
        (void)make_optimizer(a.name, a.settings);
    } catch (const InputError& e) {
        // The registry names "optimizer" or "optimizer_settings.<key>": point into this entry.
        const std::string prefix = "optimizer_settings";
        const std::string& f = e.field();
        throw e.renamed(f.rfind(prefix, 0) == 0 ? o.path_of("settings") + f.substr(prefix.size())
                                                : o.path_of("name"));
    }
    return a;
}

CompareObjective objective_from_json(const nlohmann::json& j, const std::string& path) {
    JsonObject o(j, path);
    CompareObjective ob;
    std::string label;
    o.get("label", label);
    if (const nlohmann::json* t = o.raw("targets")) {
        if (!t->is_array())
            throw InputError(o.path_of("targets"),
                             "must be an array of objective values (omit it to derive them)");
        for (std::size_t i = 0; i < t->size(); ++i) {
            const double v =
                json_double((*t)[i], o.path_of("targets") + "[" + std::to_string(i) + "]");
            require(std::isfinite(v) && v >= 0.0 && v <= 1e6,
                    o.path_of("targets") + "[" + std::to_string(i) + "]", "in [0, 1e6]");
            ob.targets.push_back(v);
        }
        std::sort(ob.targets.begin(), ob.targets.end());
        ob.targets.erase(std::unique(ob.targets.begin(), ob.targets.end()), ob.targets.end());
    }
    ob.settings = objective_settings_from_json(without(j, {"label", "targets"}), path);
    ob.label = label.empty() ? ob.settings.kind : label;
    check_label(ob.label, o.path_of("label"));
    return ob;
}

}  // namespace

CompareConfig compare_config_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    CompareConfig c;
    std::string schema;
    if (o.get("schema", schema) && schema != kCompareSchema)
        throw InputError(o.path_of("schema"), std::string("must be \"") + kCompareSchema +
                                                  "\" (got \"" + schema + "\")");

    auto list = [&](const char* key, std::size_t max) -> const nlohmann::json* {
        const nlohmann::json* v = o.raw(key);
        if (v && (!v->is_array() || v->empty() || v->size() > max))
            throw InputError(o.path_of(key),
                             "must be an array of 1 to " + std::to_string(max) + " entries");
        return v;
    };
    if (const nlohmann::json* a = list("optimizers", 200)) {
        for (std::size_t i = 0; i < a->size(); ++i)
            c.optimizers.push_back(optimizer_from_json(
                (*a)[i], o.path_of("optimizers") + "[" + std::to_string(i) + "]"));
    } else {
        c.optimizers = default_optimizers();
    }
    if (const nlohmann::json* a = list("objectives", 20)) {
        for (std::size_t i = 0; i < a->size(); ++i)
            c.objectives.push_back(objective_from_json(
                (*a)[i], o.path_of("objectives") + "[" + std::to_string(i) + "]"));
    } else {
        c.objectives = default_objectives();
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < c.optimizers.size(); ++i)
        require(
            seen.insert(c.optimizers[i].label).second,
            o.path_of("optimizers") + "[" + std::to_string(i) + "].label",
            "unique (\"" + c.optimizers[i].label + "\" is used twice; give each entry a label)");
    seen.clear();
    for (std::size_t i = 0; i < c.objectives.size(); ++i)
        require(seen.insert(c.objectives[i].label).second,
                o.path_of("objectives") + "[" + std::to_string(i) + "].label",
                "unique (\"" + c.objectives[i].label + "\" is used twice)");

    if (const nlohmann::json* m = o.raw("instances")) {
        JsonObject mo(*m, o.path_of("instances"));
        mo.get("count", c.instances);
        mo.get("porosity", c.medium.porosity);
        mo.get("radius", c.medium.radius);
        mo.get("radius_max", c.medium.radius_max);
        mo.get("overlapping", c.medium.overlapping);
        mo.get("gap", c.medium.gap_factor);
        mo.get("seed", c.medium.seed);
        mo.finish();
        require(c.instances >= 1 && c.instances <= 1000, mo.path_of("count"),
                "an integer in [1, 1000]");
        try {
            c.medium.validate();
        } catch (const InputError& e) {
            throw e.renamed(mo.path_of(e.field().c_str()));
        }
    }

    std::uint64_t seed = 1;
    o.get("seed", seed);
    if (const nlohmann::json* s = o.raw("seeds")) {
        if (s->is_array()) {
            require(!s->empty() && s->size() <= 10000, o.path_of("seeds"),
                    "a count in [1, 10000] or a list of 1 to 10000 seeds");
            std::set<std::uint64_t> distinct;
            for (std::size_t i = 0; i < s->size(); ++i) {
                const std::string p = o.path_of("seeds") + "[" + std::to_string(i) + "]";
                require((*s)[i].is_number_unsigned(), p, "a non-negative integer");
                c.seeds.push_back((*s)[i].get<std::uint64_t>());
                require(distinct.insert(c.seeds.back()).second, p, "distinct from the other seeds");
            }
        } else {
            const long n = json_integer(*s, o.path_of("seeds"), 1, 10000);
            for (long k = 0; k < n; ++k) c.seeds.push_back(seed + static_cast<std::uint64_t>(k));
        }
    } else {
        for (int k = 0; k < 10; ++k) c.seeds.push_back(seed + static_cast<std::uint64_t>(k));
    }

    if (const nlohmann::json* b = o.raw("budget")) {
        JsonObject bo(*b, o.path_of("budget"));
        bo.get("evaluations", c.evaluations);
        bo.finish();  // no time budget: a comparison must not depend on the machine
        require(c.evaluations >= 2 && c.evaluations <= 10000000L, bo.path_of("evaluations"),
                "an integer in [2, 10000000]");
    }
    if (const nlohmann::json* h = o.raw("held_out")) {
        JsonObject ho(*h, o.path_of("held_out"));
        ho.get("starts", c.held_out.starts);
        ho.get("epsilons", c.held_out.epsilons);
        ho.get("headline_epsilon", c.headline_epsilon);
        ho.get("inlet", c.held_out.inlet);
        ho.finish();
        try {
            c.held_out.validate();
        } catch (const InputError& e) {
            const std::string prefix = "robustness.";
            throw e.renamed(ho.path_of(
                e.field().substr(e.field().rfind(prefix, 0) == 0 ? prefix.size() : 0).c_str()));
        }
        require(std::find(c.held_out.epsilons.begin(), c.held_out.epsilons.end(),
                          c.headline_epsilon) != c.held_out.epsilons.end(),
                ho.path_of("headline_epsilon"), "one of held_out.epsilons");
    }
    if (const nlohmann::json* p = o.raw("params"))
        c.params = params_from_json(*p, SimParams{}, o.path_of("params"));

    bool reference_given = o.get("reference", c.reference);
    o.finish();
    if (reference_given) {
        require(std::any_of(c.optimizers.begin(), c.optimizers.end(),
                            [&](const CompareOptimizer& a) { return a.label == c.reference; }),
                o.path_of("reference"),
                "the label of one of the optimizers (got \"" + c.reference + "\")");
    } else {
        auto ls = std::find_if(c.optimizers.begin(), c.optimizers.end(),
                               [](const CompareOptimizer& a) { return a.name == "local-search"; });
        c.reference = (ls != c.optimizers.end() ? *ls : c.optimizers.front()).label;
    }
    require(c.runs() <= 10000000L, o.path_of("seeds"),
            "few enough: optimizers x objectives x instances x seeds <= 10000000");
    return c;
}

nlohmann::json compare_config_to_json(const CompareConfig& c) {
    nlohmann::json opts = nlohmann::json::array(), objs = nlohmann::json::array();
    for (const CompareOptimizer& a : c.optimizers) {
        opts.push_back({{"name", a.name}, {"label", a.label}, {"settings", a.settings}});
        if (a.encoding.kind != "none") opts.back()["encoding"] = encoding_settings_to_json(a.encoding);
    }
    for (const CompareObjective& ob : c.objectives) {
        nlohmann::json j = objective_settings_to_json(ob.settings);
        j["label"] = ob.label;
        if (!ob.targets.empty()) j["targets"] = ob.targets;
        objs.push_back(j);
    }
    return {{"schema", kCompareSchema},
            {"optimizers", opts},
            {"objectives", objs},
            {"instances",
             {{"count", c.instances},
              {"porosity", c.medium.porosity},
              {"radius", c.medium.radius},
              {"radius_max", c.medium.radius_max},
              {"overlapping", c.medium.overlapping},
              {"gap", c.medium.gap_factor},
              {"seed", c.medium.seed}}},
            {"seeds", c.seeds},
            {"budget", {{"evaluations", c.evaluations}}},
            {"reference", c.reference},
            {"held_out",
             {{"starts", c.held_out.starts},
              {"epsilons", c.held_out.epsilons},
              {"headline_epsilon", c.headline_epsilon},
              {"inlet", c.held_out.inlet}}},
            {"params", params_to_json(c.params)}};
}

}  // namespace droptort
