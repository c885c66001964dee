// The optimizer registry: droptort's own methods, every NLopt and pagmo algorithm, plug-ins.
#include "search/registry.hpp"

#include <mutex>

#include "core/input_error.hpp"
#include "core/nearest_name.hpp"
#include "search/beam_search.hpp"
#include "search/local_search.hpp"
#include "search/map_elites.hpp"
#include "search/nlopt_optimizer.hpp"
#include "search/pagmo_optimizer.hpp"
#include "search/path_guided.hpp"
#include "search/ramp_search.hpp"
#include "search/random_search.hpp"

namespace droptort {

namespace {

std::mutex& registry_mutex() {
    static std::mutex m;
    return m;
}

std::vector<OptimizerSpec>& registry() {
    static std::vector<OptimizerSpec> v = [] {
        std::vector<OptimizerSpec> r = {local_search_spec(), random_search_spec(), path_guided_spec(),
                                        ramp_search_spec(),  beam_spec(),          map_elites_spec()};
        for (OptimizerSpec& s : nlopt_specs()) r.push_back(std::move(s));
        for (OptimizerSpec& s : pagmo_specs()) r.push_back(std::move(s));
        return r;
    }();
    return v;
}

}  // namespace

std::vector<OptimizerSpec> optimizer_specs() {
    std::lock_guard<std::mutex> lock(registry_mutex());
    return registry();
}

bool is_registered_optimizer(const std::string& name) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    for (const OptimizerSpec& s : registry())
        if (s.name == name) return true;
    return false;
}

OptimizerSpec optimizer_spec(const std::string& name) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    std::vector<std::string> names;
    for (const OptimizerSpec& s : registry()) {
        if (s.name == name) return s;
        names.push_back(s.name);
    }
    throw InputError("optimizer", "unknown optimizer \"" + name + "\"" + did_you_mean(name, names) +
                                      " (droptort optimizers lists them)");
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const nlohmann::json& settings,
                                          const std::string& path) {
    return optimizer_spec(name).make(settings, path);
}

nlohmann::json optimizer_spec_to_json(const OptimizerSpec& s) {
    nlohmann::json settings = nlohmann::json::array();
    for (const SettingInfo& i : s.settings()) settings.push_back(setting_info_to_json(i));
    return {{"name", s.name},
            {"family", s.family},
            {"summary", s.summary},
            {"description", s.description},
            {"reference", s.reference},
            {"settings", settings}};
}

void register_optimizer(OptimizerSpec spec) {
    if (spec.name.empty() || !spec.make) throw InputError("optimizer", "a plug-in needs a name and a make function");
    if (!spec.settings) spec.settings = [] { return std::vector<SettingInfo>{}; };
    std::lock_guard<std::mutex> lock(registry_mutex());
    for (const OptimizerSpec& s : registry())
        if (s.name == spec.name) throw InputError("optimizer", "\"" + spec.name + "\" is registered already");
    registry().push_back(std::move(spec));
}

}  // namespace droptort
