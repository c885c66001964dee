// droptort optimizers [NAME] and droptort reference: what the registry, the settings tables,
// the record schema and the command line itself say about themselves, for people (a listing)
// and for the generated documentation (--json).
#include <cctype>
#include <cstdio>
#include <map>
#include <string>

#include "core/settings_table.hpp"
#include "experiments/cli/commands.hpp"
#include "objectives/tortuosity_objective.hpp"
#include "search/eval_record.hpp"
#include "search/registry.hpp"

namespace droptort {

namespace {

nlohmann::json settings_json(const std::vector<SettingInfo>& settings) {
    nlohmann::json a = nlohmann::json::array();
    for (const SettingInfo& s : settings) a.push_back(setting_info_to_json(s));
    return a;
}

std::string default_text(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_array() && v.empty()) return "(drawn)";
    return v.dump();
}

void print_spec(const OptimizerSpec& s) {
    std::printf("%s (%s): %s\n\n%s\n", s.name.c_str(), s.family.c_str(), s.summary.c_str(), s.description.c_str());
    if (!s.reference.empty()) std::printf("\nReference: %s\n", s.reference.c_str());
    const auto settings = s.settings();
    if (settings.empty()) {
        std::printf("\nNo settings.\n");
        return;
    }
    std::printf("\nSettings (optimizer_settings in a config):\n");
    for (const SettingInfo& i : settings) {
        std::printf("  %-18s %-8s default %-10s %s\n", i.name.c_str(), setting_type_name(i.type).c_str(),
                    default_text(i.default_value).c_str(), i.range.c_str());
        std::printf("  %-18s %s%s\n", "", i.doc.c_str(), i.applies.empty() ? "" : (" (with " + i.applies + ")").c_str());
    }
}

// A flag by its names; a positional argument by its name in capitals (its name in --help is
// lower case: "name"), as the docs write a command's arguments.
nlohmann::json option_json(const CLI::Option* o) {
    std::string flag;
    for (const std::string& n : o->get_lnames()) flag += (flag.empty() ? "--" : ", --") + n;
    for (const std::string& n : o->get_snames()) flag += (flag.empty() ? "-" : ", -") + n;
    const bool positional = flag.empty();
    if (positional)
        for (const char ch : o->get_name()) flag += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::string type = o->get_type_name();
    if (o->get_expected_min() == 0) type = "flag";
    const std::string d = o->get_default_str();
    return {{"flag", flag},
            {"type", type},
            {"default", d.empty() ? nlohmann::json(nullptr) : nlohmann::json(d)},
            {"doc", o->get_description()},
            {"positional", positional},
            {"required", o->get_required()}};
}

nlohmann::json options_json(const CLI::App* app) {
    nlohmann::json a = nlohmann::json::array();
    for (const CLI::Option* o : app->get_options()) {
        if (o->get_lnames().size() == 1 && o->get_lnames()[0] == "help") continue;
        a.push_back(option_json(o));
    }
    return a;
}

}  // namespace

Command add_optimizers_command(CLI::App& app, const GlobalOptions&) {
    auto* cmd = app.add_subcommand("optimizers", "List every optimizer, or one optimizer's settings");
    auto name = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("name", *name, "An optimizer's name: what it does, its reference and every setting");
    cmd->add_flag("--json", *json, "As JSON (name, family, summary, description, reference, settings)");
    return [name, json] {
        if (!name->empty()) {
            const OptimizerSpec s = optimizer_spec(*name);
            if (*json) std::printf("%s\n", optimizer_spec_to_json(s).dump(1).c_str());
            else print_spec(s);
            return 0;
        }
        const auto specs = optimizer_specs();
        if (*json) {
            nlohmann::json a = nlohmann::json::array();
            for (const OptimizerSpec& s : specs) a.push_back(optimizer_spec_to_json(s));
            std::printf("%s\n", a.dump(1).c_str());
            return 0;
        }
        for (const OptimizerSpec& s : specs) std::printf("%-28s %s\n", s.name.c_str(), s.summary.c_str());
        std::printf("\n`droptort optimizers NAME` shows an optimizer's settings with their defaults and ranges.\n");
        return 0;
    };
}

Command add_reference_command(CLI::App& app, const GlobalOptions&) {
    auto* cmd = app.add_subcommand(
        "reference", "Print what the documentation's reference pages are made of, as JSON: commands, flags, optimizers "
                     "and their settings, the objective's settings, the trace's columns");
    auto json = std::make_shared<bool>(true);
    cmd->add_flag("--json", *json, "As JSON (the only form)");
    return [&app, json] {
        nlohmann::json commands = nlohmann::json::array();
        for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
            commands.push_back({{"name", sub->get_name()}, {"doc", sub->get_description()}, {"options", options_json(sub)}});
        nlohmann::json optimizers = nlohmann::json::array();
        for (const OptimizerSpec& s : optimizer_specs()) optimizers.push_back(optimizer_spec_to_json(s));
        const nlohmann::json doc = {{"version", version_string()},
                                    {"global_options", options_json(&app)},
                                    {"commands", commands},
                                    {"optimizers", optimizers},
                                    {"objective", {{"settings", settings_json(objective_settings_table().info())}}},
                                    {"record", {{"fields", record_fields_to_json()}}}};
        std::printf("%s\n", doc.dump(1).c_str());
        return 0;
    };
}

}  // namespace droptort
