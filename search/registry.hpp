#pragma once
/// \file
/// The optimizer registry: every name droptort accepts, each with its settings table (which
/// parses and validates its settings strictly and documents them) and what it does. The
/// command line, the Python module, the comparisons and the generated reference all read it;
/// a plug-in adds itself with register_optimizer.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/settings_table.hpp"
#include "search/optimizer.hpp"

namespace droptort {

/// One registered optimizer: its name, what it is, its settings table and how to make it.
struct OptimizerSpec {
    std::string name;         ///< "ramp-search", "nlopt:LN_COBYLA", ...
    std::string family;       ///< "paper", "baseline", "structure", "nlopt", "pagmo" (a plug-in: its own)
    std::string summary;      ///< one line, for listings
    std::string description;  ///< what it does and when to use it, for the reference
    std::string reference;    ///< the paper it implements ("" for droptort's own methods)
    std::function<std::vector<SettingInfo>()> settings;  ///< its settings table's rows (null: none)
    /// Throws InputError naming the setting under 'path' for a bad or unknown one.
    std::function<std::unique_ptr<Optimizer>(const nlohmann::json& settings, const std::string& path)> make;
};

/// Every registered optimizer, in listing order (droptort's own first, then NLopt's and
/// pagmo's algorithms, then plug-ins in the order they were registered).
std::vector<OptimizerSpec> optimizer_specs();
bool is_registered_optimizer(const std::string& name);
/// The spec of a name; InputError("optimizer", ...) naming the nearest valid name otherwise.
OptimizerSpec optimizer_spec(const std::string& name);
/// The optimizer of a name with its settings (an object; absent keys keep their defaults).
std::unique_ptr<Optimizer> make_optimizer(const std::string& name,
                                          const nlohmann::json& settings = nlohmann::json::object(),
                                          const std::string& path = "optimizer_settings");
/// A spec as the reference lists it: name, family, summary, description, reference, settings.
nlohmann::json optimizer_spec_to_json(const OptimizerSpec& spec);
// Adds a plug-in under spec.name (InputError if the name is taken). Thread-safe.
void register_optimizer(OptimizerSpec spec);

/// The spec of an optimizer class whose settings struct has a table: make() parses with it.
template <class O, class S>
OptimizerSpec table_spec(std::string name, std::string family, std::string summary, std::string description,
                         std::string reference, const SettingsTable<S>& table) {
    OptimizerSpec s{std::move(name), std::move(family), std::move(summary), std::move(description), std::move(reference),
                    [&table] { return table.info(); },
                    [&table](const nlohmann::json& j, const std::string& path) -> std::unique_ptr<Optimizer> {
                        return std::make_unique<O>(table.parse(j, path));
                    }};
    return s;
}

}  // namespace droptort
