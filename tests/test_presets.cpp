// The committed parameter presets (experiments/params/) and the sweep configs that use them
// load and validate; the default preset is SimParams' defaults, and a config that names a
// preset file gets exactly that preset. The committed search and compare configs load too.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "experiments/compare/compare_config.hpp"
#include "experiments/output/file_io.hpp"
#include "search/search_config.hpp"
#include "experiments/sweep/sweep_config.hpp"

namespace droptort {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = DROPTORT_SOURCE_DIR;

SimParams preset(const std::string& name) {
    const fs::path f = kSource / "experiments" / "params" / name;
    return params_from_json(read_json_file(f.string(), "preset"), SimParams{}, f.string());
}

SweepConfig sweep(const std::string& name) {
    const fs::path f = kSource / "experiments" / "configs" / name;
    return sweep_config_from_json(read_json_file(f.string(), "config"), f.string());
}

TEST(Presets, EveryParamsPresetLoadsAndValidates) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(kSource / "experiments" / "params"))
        if (e.path().extension() == ".json") {
            EXPECT_NO_THROW(preset(e.path().filename().string()).validate()) << e.path();
            ++n;
        }
    EXPECT_GE(n, 2);
}

TEST(Presets, DefaultPresetIsTheBuiltInDefault) {
    EXPECT_EQ(params_to_json(preset("default.json")), params_to_json(SimParams{}));
}

TEST(Presets, ConvergedPresetDiffersFromTheDefaultOnlyInItsStep) {
    // The study found dt the one setting that moves T beyond its SE (results/convergence/).
    nlohmann::json a = params_to_json(preset("converged.json")), b = params_to_json(SimParams{});
    EXPECT_LT(a["dt"].get<double>(), b["dt"].get<double>());
    a.erase("dt");
    b.erase("dt");
    EXPECT_EQ(a, b);
}

TEST(Presets, EverySweepConfigLoadsAndTheConvergedOneUsesThePreset) {
    for (const auto& e : fs::directory_iterator(kSource / "experiments" / "configs")) {
        const std::string name = e.path().filename().string();
        if (name.rfind("fig4-", 0) == 0 || name.rfind("convergence-", 0) == 0) {
            EXPECT_NO_THROW(sweep(name)) << name;
        }
    }
    // Fig. 4 at the converged preset, the default paired with it on the same media and starts.
    const SweepConfig c = sweep("fig4-converged.json");
    EXPECT_EQ(params_to_json(c.params), params_to_json(preset("converged.json")));
    ASSERT_EQ(c.variants.size(), 1u);
    EXPECT_EQ(params_to_json(c.variants[0].params), params_to_json(preset("default.json")));
}

TEST(Presets, EverySearchAndCompareConfigLoads) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(kSource / "experiments" / "configs")) {
        const std::string name = e.path().filename().string(), f = e.path().string();
        if (name.rfind("search-", 0) == 0) {
            EXPECT_NO_THROW(search_config_from_json(read_json_file(f, "config"), f)) << name;
            ++n;
        } else if (name.rfind("compare-", 0) == 0) {
            EXPECT_NO_THROW(compare_config_from_json(read_json_file(f, "config"), f)) << name;
            ++n;
        }
    }
    EXPECT_GE(n, 8);
    // The default search's objective sees the droplets that enter away from the middle.
    const std::string f = (kSource / "experiments" / "configs" / "search-default.json").string();
    EXPECT_GT(search_config_from_json(read_json_file(f, "config"), f).objective.inlet_starts, 0);
}

TEST(Presets, AParamsFileIsReadRelativeToTheConfigAndItsErrorsNameIt) {
    const fs::path dir =
        fs::temp_directory_path() / ("droptort_presets_" + std::to_string(::getpid()));
    fs::create_directories(dir / "sub");
    {
        std::ofstream((dir / "sub" / "p.json").string())
            << R"({"dt": 1e-5, "constraint_passes": 7})";
        std::ofstream((dir / "bad.json").string()) << R"({"constraint_passes": 500})";
    }
    const nlohmann::json j = {{"params", "sub/p.json"},
                              {"variants", {{{"name", "v"}, {"params", "bad.json"}}}}};
    try {
        sweep_config_from_json(j, (dir / "c.json").string());
        ADD_FAILURE() << "a preset with 500 passes was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("variants[0].params.constraint_passes"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("[0, 100]"), std::string::npos) << e.what();
    }
    const SweepConfig c =
        sweep_config_from_json({{"params", "sub/p.json"}}, (dir / "c.json").string());
    EXPECT_EQ(c.params.dt, 1e-5);
    EXPECT_EQ(c.params.constraint_passes, 7);
    EXPECT_EQ(c.params.np, SimParams{}.np);  // fields the preset leaves out keep the defaults
    fs::remove_all(dir);
}

}  // namespace
}  // namespace droptort
