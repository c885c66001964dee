// Hand-edited and hostile input to every command, as a table: malformed JSON, wrong types,
// unknown keys, non-finite numbers (JSON has no NaN or Infinity: those tokens are malformed,
// and nlohmann reports 1e999 as a number overflow at the number), out-of-range values, sizes that would exhaust memory or
// never end, unreadable files and unwritable outputs. Each case must exit 2 with exactly one
// line on stderr naming the field, and leave no file behind (no output, no temporary).
// Root-proof: tests run as root in CI, where chmod 000 does not stop a read, so an unreadable
// file is a directory given as a file, and an unwritable folder is one under a regular file.
#include <set>
#include <vector>

#include "cli_runner.hpp"

#include "core/medium.hpp"

namespace droptort {
namespace {

namespace fs = std::filesystem;

struct HostileCase {
    const char* command;  // droptort arguments; {d} is the test's scratch folder
    const char* field;    // what stderr must name
};

const std::string kMedium = R"({"schema": "droptort.medium/1", "domain": {"width": 1, "height": 1},
                               "grains": [{"x": 0.5, "y": 0.5, "r": 0.05}, {"x": 0.2, "y": 0.3, "r": 0.05}]})";

std::string medium_with(const std::string& grains, const std::string& domain = R"({"width": 1, "height": 1})") {
    return R"({"schema": "droptort.medium/1", "domain": )" + domain + R"(, "grains": )" + grains + "}";
}

// The files the table refers to: name -> content.
std::vector<std::pair<std::string, std::string>> hostile_files() {
    std::string many = "[";
    for (int i = 0; i <= kMaxGrains; ++i) many += std::string(i ? "," : "") + R"({"x": 0.5, "y": 0.5, "r": 0.01})";
    many += "]";
    return {
        {"m.json", kMedium},
        {"a_file", "not a folder"},
        // media
        {"nan.json", medium_with(R"([{"x": NaN, "y": 0.5, "r": 0.05}])")},
        {"infinity.json", medium_with(R"([{"x": 0.5, "y": 0.5, "r": Infinity}])")},
        {"inf_width.json", medium_with("[]", R"({"width": 1e999, "height": 1})")},
        {"inf_radius.json", medium_with(R"([{"x": 0.5, "y": 0.5, "r": 1e999}])")},
        {"zero_radius.json", medium_with(R"([{"x": 0.5, "y": 0.5, "r": 0}])")},
        {"neg_height.json", medium_with("[]", R"({"width": 1, "height": -1})")},
        {"string_x.json", medium_with(R"([{"x": "0.5", "y": 0.5, "r": 0.05}])")},
        {"grain_key.json", medium_with(R"([{"x": 0.5, "y": 0.5, "r": 0.05, "z": 0}])")},
        {"grains_object.json", medium_with(R"({"x": 0.5})")},
        {"schema_number.json", R"({"schema": 5, "domain": {"width": 1, "height": 1}, "grains": []})"},
        {"no_domain.json", R"({"schema": "droptort.medium/1", "grains": []})"},
        {"array.json", "[1, 2, 3]"},
        {"empty.json", ""},
        {"many_grains.json", medium_with(many)},
        {"truncated_best.json", R"({"schema": "droptort.best/1", "medium": )" + kMedium + "}"},
        // parameters
        {"np_big.json", R"({"np": 5000})"},
        {"np_real.json", R"({"np": 3.5})"},
        {"dt_neg.json", R"({"dt": -1e-5})"},
        {"dt_tiny.json", R"({"dt": 1e-300})"},
        {"r0_zero.json", R"({"R0": 0})"},
        {"gravity_short.json", R"({"gravity": [0]})"},
        {"gravity_inf.json", R"({"gravity": [0, 1e999]})"},
        {"mass_string.json", R"({"point_mass": "heavy"})"},
        {"params_key.json", R"({"colour": 1})"},
        {"max_time_inf.json", R"({"max_time": 1e999})"},
        // search configs
        {"s_nan.json", R"({"objective": {"kind": "robust", "jitter": NaN}})"},
        {"s_starts0.json", R"({"objective": {"starts": 0}})"},
        {"s_inlet_single.json", R"({"objective": {"kind": "single", "inlet_starts": 4}})"},
        {"s_jitter_inf.json", R"({"objective": {"jitter": 1e999}})"},
        {"s_eval0.json", R"({"budget": {"evaluations": 0}})"},
        {"s_seconds.json", R"({"budget": {"seconds": -1}})"},
        {"s_cpu_seconds.json", R"({"budget": {"cpu_seconds": 1e9}})"},
        {"s_robust0.json", R"({"robustness": {"starts": 0}})"},
        {"s_eps.json", R"({"robustness": {"epsilons": [1e999]}})"},
        {"s_inlet.json", R"({"robustness": {"inlet": "yes"}})"},
        {"s_params.json", R"({"params": {"dt": 0}})"},
        {"s_medium.json", R"({"medium": )" + medium_with(R"([{"x": 0.5, "y": 0.5, "r": -1}])") + "}"},
        {"s_medium_type.json", R"({"medium": 3})"},
        {"s_batch.json", R"({"optimizer": "local-search", "optimizer_settings": {"batch": 0}})"},
        {"s_optimizer.json", R"({"optimizer": "simulated-annealing"})"},
        {"s_restrict.json", R"({"restrict": {"distance": -1}})"},
        {"s_seed.json", R"({"seed": -1})"},
        {"s_key.json", R"({"budget": {"evaluations": 10, "minutes": 1}})"},
        {"no_grains.json", medium_with("[]")},
        // sweep configs
        {"w_porosity1.json", R"({"porosities": [0.5, 1]})"},
        {"w_porosity0.json", R"({"porosities": [0]})"},
        {"w_empty.json", R"({"porosities": []})"},
        {"w_tiny_porosity.json", R"({"porosities": [1e-300]})"},
        {"w_media0.json", R"({"media": 0})"},
        {"w_droplets.json", R"({"droplets": -1})"},
        {"w_radius0.json", R"({"radius": 0})"},
        {"w_radius_inf.json", R"({"radius": 1e999})"},
        {"w_tiny_radius.json", R"({"porosities": [0.5], "radius": 1e-6})"},
        {"w_total.json", R"({"media": 100000, "droplets": 100000})"},
        {"w_dt.json", R"({"sensitivity": {"dt": [1e-300]}})"},
        {"w_interval.json", R"({"sensitivity": {"path_sample_interval": [1.5]}})"},
        {"w_fig3.json", R"({"fig3": {"droplets": -1}})"},
        {"w_fig5.json", R"({"fig5": {"porosity": 2}})"},
        {"w_np.json", R"({"params": {"np": 2}})"},
        {"w_schema.json", R"({"schema": "droptort.search/1"})"},
        {"w_infinity.json", R"({"porosities": [Infinity]})"},
        {"w_key.json", R"({"fig3": {"colour": 1}})"},
        // compare configs
        {"c_malformed.json", R"({"optimizers": [)"},
        {"c_nan.json", R"({"budget": {"evaluations": NaN}})"},
        {"c_key.json", R"({"budget": {"evaluations": 10, "seconds": 5}})"},
        {"c_optimizer.json", R"({"optimizers": [{"name": "nlopt:LN_FOO"}]})"},
        {"c_setting.json", R"({"optimizers": [{"name": "pagmo:cmaes", "settings": {"sigma0": 0}}]})"},
        {"c_seeds.json", R"({"seeds": 0})"},
        {"c_instances.json", R"({"instances": {"count": 2, "porosity": 1.5}})"},
        {"c_radius.json", R"({"instances": {"radius": -0.05}})"},
        {"c_np.json", R"({"params": {"np": 2}})"},
        {"c_budget.json", R"({"budget": {"evaluations": 1e999}})"},
        {"c_objective.json", R"({"objectives": [{"kind": "robust", "starts": 0}]})"},
        {"c_tiny.json", R"({"optimizers": [{"name": "random-search"}], "objectives": [{"kind": "single"}],
                            "instances": {"count": 1}, "seeds": 1, "budget": {"evaluations": 2}})"},
        {"tiny_sweep.json", R"({"porosities": [0.8], "media": 1, "droplets": 1, "fig3": {"droplets": 0},
                              "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})"},
    };
}

const HostileCase kCases[] = {
    // generate
    {"generate --porosity 1 --out {d}/out/m.json", "--porosity: must be in (0, 1)"},
    {"generate --porosity 0.7 --radius 0 --out {d}/out/m.json", "--radius: must be in (0"},
    {"generate --porosity 0.7 --radius 1e999 --out {d}/out/m.json", "--radius"},
    {"generate --porosity 1e-300 --out {d}/out/m.json", "--porosity: needs"},
    {"generate --porosity 0.5 --radius 1e-5 --out {d}/out/m.json", "--porosity: needs"},
    {"generate --count 100000000 --out {d}/out/m.json", "--count: must be in [0, 20000]"},
    {"generate --porosity 0.7 --width 0 --out {d}/out/m.json", "--width: must be in (0, 1e6]"},
    {"generate --porosity 0.7 --height 1e999 --out {d}/out/m.json", "--height"},
    {"generate --porosity 0.7 --non-overlapping --gap -1 --out {d}/out/m.json", "--gap: must be in [0, 10]"},
    {"generate --porosity 0.7 --radius 0.05 --radius-max 0.01 --out {d}/out/m.json", "--radius-max"},
    {"generate --porosity 0.7 --out {d}/a_file/m.json", "--out: cannot create folder"},
    {"generate --porosity 0.7 --out {d}", "--out"},
    {"generate --porosity 0.7 --out {d}/out/m.json --png {d}/a_file/m.png", "--png: cannot create folder"},
    // simulate: media
    {"simulate --medium {d}/nan.json --out {d}/out/r.json", "not valid JSON"},
    {"simulate --medium {d}/infinity.json --out {d}/out/r.json", "not valid JSON"},
    {"simulate --medium {d}/empty.json --out {d}/out/r.json", "not valid JSON"},
    {"simulate --medium {d}/inf_width.json --out {d}/out/r.json", "number overflow parsing '1e999'"},
    {"simulate --medium {d}/inf_radius.json --out {d}/out/r.json", "number overflow parsing '1e999'"},
    {"simulate --medium {d}/zero_radius.json --out {d}/out/r.json", "grains[0].r: must be in (0"},
    {"simulate --medium {d}/neg_height.json --out {d}/out/r.json", "domain.height: must be in (0"},
    {"simulate --medium {d}/string_x.json --out {d}/out/r.json", "grains[0].x: must be a number"},
    {"simulate --medium {d}/grain_key.json --out {d}/out/r.json", "grains[0].z: unknown key"},
    {"simulate --medium {d}/grains_object.json --out {d}/out/r.json", "grains: must be an array"},
    {"simulate --medium {d}/schema_number.json --out {d}/out/r.json", "schema: must be a string"},
    {"simulate --medium {d}/no_domain.json --out {d}/out/r.json", "domain: is required"},
    {"simulate --medium {d}/array.json --out {d}/out/r.json", "must be a JSON object"},
    {"simulate --medium {d}/many_grains.json --out {d}/out/r.json", "grains: must hold at most 20000 grains"},
    {"simulate --medium {d}/truncated_best.json --out {d}/out/r.json", "incomplete best file"},
    {"simulate --medium {d} --out {d}/out/r.json", "--medium: cannot read"},
    {"simulate --medium {d}/missing.json --out {d}/out/r.json", "--medium: cannot read"},
    // simulate: parameters, starts, outputs
    {"simulate --medium {d}/m.json --params {d}/np_big.json --out {d}/out/r.json", "np: must be an integer in [3, 4096]"},
    {"simulate --medium {d}/m.json --params {d}/np_real.json --out {d}/out/r.json", "np: must be an integer"},
    {"simulate --medium {d}/m.json --params {d}/dt_neg.json --out {d}/out/r.json", "dt: must be in (0, 0.01]"},
    {"simulate --medium {d}/m.json --params {d}/dt_tiny.json --out {d}/out/r.json", "dt: must be >= max_time / 1e+07"},
    {"simulate --medium {d}/m.json --params {d}/r0_zero.json --out {d}/out/r.json", "R0: must be > 0"},
    {"simulate --medium {d}/m.json --params {d}/gravity_short.json --out {d}/out/r.json", "gravity: must be an array"},
    {"simulate --medium {d}/m.json --params {d}/gravity_inf.json --out {d}/out/r.json", "number overflow parsing '1e999'"},
    {"simulate --medium {d}/m.json --params {d}/mass_string.json --out {d}/out/r.json", "point_mass: must be a number"},
    {"simulate --medium {d}/m.json --params {d}/params_key.json --out {d}/out/r.json", "colour: unknown key"},
    {"simulate --medium {d}/m.json --params {d}/max_time_inf.json --out {d}/out/r.json", "number overflow parsing '1e999'"},
    {"simulate --medium {d}/m.json --params {d} --out {d}/out/r.json", "--params: cannot read"},
    {"simulate --medium {d}/m.json --x0 1e999 --out {d}/out/r.json", "--x0: must be in [0, width]"},
    {"simulate --medium {d}/m.json --x0 -0.5 --out {d}/out/r.json", "--x0: must be in [0, width]"},
    {"simulate --porosity 1.5 --out {d}/out/r.json", "--porosity: must be in (0, 1)"},
    {"simulate --medium {d}/m.json --out {d}/a_file/r.json", "--out: cannot create folder"},
    {"simulate --medium {d}/m.json --png {d}/a_file/r.png", "--png: cannot create folder"},
    // search
    {"search --config {d}/s_nan.json --out {d}/out/s", "not valid JSON"},
    {"search --config {d}/s_starts0.json --out {d}/out/s", "objective.starts: must be an integer in [1, 4096]"},
    {"search --config {d}/s_inlet_single.json --out {d}/out/s", "objective.inlet_starts: is not used with these settings (it applies only with kind robust)"},
    {"search --config {d}/s_jitter_inf.json --out {d}/out/s", "number overflow parsing '1e999'"},
    {"search --config {d}/s_eval0.json --out {d}/out/s", "budget.evaluations: must be an integer in [1, 1000000000]"},
    {"search --config {d}/s_seconds.json --out {d}/out/s", "budget.seconds: must be in [0, 1e7]"},
    {"search --config {d}/s_cpu_seconds.json --out {d}/out/s", "budget.cpu_seconds: must be in [0, 1e8] (0: none)"},
    {"search --config {d}/s_robust0.json --out {d}/out/s", "robustness.starts: must be an integer in [1, 100000]"},
    {"search --config {d}/s_eps.json --out {d}/out/s", "number overflow parsing '1e999'"},
    {"search --config {d}/s_inlet.json --out {d}/out/s", "robustness.inlet: must be true or false"},
    {"search --config {d}/s_params.json --out {d}/out/s", "params.dt: must be in (0, 0.01]"},
    {"search --config {d}/s_medium.json --out {d}/out/s", "medium.grains[0].r: must be in (0"},
    {"search --config {d}/s_medium_type.json --out {d}/out/s", "medium: must be a file name"},
    {"search --config {d}/s_batch.json --out {d}/out/s", "optimizer_settings.batch: must be"},
    {"search --config {d}/s_optimizer.json --out {d}/out/s", "unknown optimizer"},
    {"search --config {d}/s_restrict.json --out {d}/out/s", "restrict.distance: must be in [0, 10]"},
    {"search --config {d}/s_seed.json --out {d}/out/s", "seed: must be a non-negative integer"},
    {"search --config {d}/s_key.json --out {d}/out/s", "budget.minutes: unknown key"},
    {"search --config {d} --out {d}/out/s", "--config: cannot read"},
    {"search --medium {d} --out {d}/out/s", "medium: cannot read"},
    {"search --medium {d}/nan.json --out {d}/out/s", "not valid JSON"},
    {"search --medium {d}/no_grains.json --out {d}/out/s", "medium: has no grains"},
    {"search --medium {d}/many_grains.json --out {d}/out/s", "grains: must hold at most 20000 grains"},
    {"search --evaluations 0 --out {d}/out/s", "--evaluations"},
    {"search --starts 0 --out {d}/out/s", "--starts"},
    {"search --jitter 1e999 --out {d}/out/s", "--jitter"},
    {"search --inlet-starts 5000 --out {d}/out/s", "--inlet-starts"},
    {"search --held-out-starts 0 --out {d}/out/s", "--held-out-starts"},
    {"search --objective single --inlet-starts 2 --out {d}/out/s", "--inlet-starts: is not used with these settings (it applies only with kind robust)"},
    {"search --time -1 --out {d}/out/s", "--time"},
    {"search --medium {d}/m.json --out {d}/a_file/s", "--out: cannot create folder"},
    // sweep
    {"sweep --config {d}/w_porosity1.json --out {d}/out/w", "porosities[1]: must be in (0, 1)"},
    {"sweep --config {d}/w_porosity0.json --out {d}/out/w", "porosities[0]: must be in (0, 1)"},
    {"sweep --config {d}/w_empty.json --out {d}/out/w", "porosities: must be a non-empty array"},
    {"sweep --config {d}/w_tiny_porosity.json --out {d}/out/w", "porosities[0]: needs"},
    {"sweep --config {d}/w_media0.json --out {d}/out/w", "media: must be an integer in [1, 100000]"},
    {"sweep --config {d}/w_droplets.json --out {d}/out/w", "droplets: must be an integer in [1, 100000]"},
    {"sweep --config {d}/w_radius0.json --out {d}/out/w", "radius: must be in (0, 0.5)"},
    {"sweep --config {d}/w_radius_inf.json --out {d}/out/w", "number overflow parsing '1e999'"},
    {"sweep --config {d}/w_tiny_radius.json --out {d}/out/w", "porosities[0]: needs"},
    {"sweep --config {d}/w_total.json --out {d}/out/w", "droplets: must be such that porosities x media x droplets"},
    {"sweep --config {d}/w_dt.json --out {d}/out/w", "sensitivity.dt: values must be >= max_time"},
    {"sweep --config {d}/w_interval.json --out {d}/out/w", "sensitivity.path_sample_interval: must be integers in [1, 1000000]"},
    {"sweep --config {d}/w_fig3.json --out {d}/out/w", "fig3.droplets: must be an integer in [0, 100000]"},
    {"sweep --config {d}/w_fig5.json --out {d}/out/w", "fig5.porosity: must be 0 (skip) or in (0, 1)"},
    {"sweep --config {d}/w_np.json --out {d}/out/w", "params.np: must be an integer in [3, 4096]"},
    {"sweep --config {d}/w_schema.json --out {d}/out/w", "schema: must be \"droptort.sweep/1\""},
    {"sweep --config {d}/w_infinity.json --out {d}/out/w", "not valid JSON"},
    {"sweep --config {d}/w_key.json --out {d}/out/w", "fig3.colour: unknown key"},
    {"sweep --config {d} --out {d}/out/w", "--config: cannot read"},
    {"sweep --config {d}/missing.json --out {d}/out/w", "--config: cannot read"},
    {"sweep --config {d}/tiny_sweep.json --out {d}/a_file/w", "--out: cannot create folder"},
    // optimizers
    {"optimizers --bogus", "bogus"},
    // compare
    {"compare --config {d}/c_malformed.json --out {d}/out/c", "not valid JSON"},
    {"compare --config {d}/c_nan.json --out {d}/out/c", "not valid JSON"},
    {"compare --config {d}/c_key.json --out {d}/out/c", "budget.seconds: unknown key"},
    {"compare --config {d}/c_optimizer.json --out {d}/out/c", "optimizers[0]"},
    {"compare --config {d}/c_setting.json --out {d}/out/c", "optimizers[0].settings.sigma0: must be in"},
    {"compare --config {d}/c_seeds.json --out {d}/out/c", "seeds: must be an integer in [1, 10000]"},
    {"compare --config {d}/c_instances.json --out {d}/out/c", "instances.porosity"},
    {"compare --config {d}/c_radius.json --out {d}/out/c", "instances.radius"},
    {"compare --config {d}/c_np.json --out {d}/out/c", "params.np: must be an integer in [3, 4096]"},
    {"compare --config {d}/c_budget.json --out {d}/out/c", "number overflow parsing '1e999'"},
    {"compare --config {d}/c_objective.json --out {d}/out/c", "objectives[0].starts"},
    {"compare --config {d} --out {d}/out/c", "--config: cannot read"},
    {"compare --config {d}/missing.json --out {d}/out/c", "--config: cannot read"},
    {"compare --config {d}/c_tiny.json --out {d}/a_file/c", "--out"},
};

class HostileInputs : public test::CliTest {
protected:
    // Every path under the scratch folder but the captured stdout / stderr.
    std::set<std::string> files() const {
        std::set<std::string> s;
        for (const auto& e : fs::recursive_directory_iterator(dir_)) {
            const std::string name = e.path().filename().string();
            if (name != "stdout" && name != "stderr") s.insert(fs::relative(e.path(), dir_).string());
        }
        return s;
    }
};

std::string with_dir(std::string s, const std::string& dir) {
    for (std::size_t p; (p = s.find("{d}")) != std::string::npos;) s.replace(p, 3, dir);
    return s;
}

TEST_F(HostileInputs, EveryCommandRejectsBadInputInOneLineAndWritesNothing) {
    for (const auto& [name, text] : hostile_files()) write(name, text);
    const std::set<std::string> before = files();
    for (const HostileCase& c : kCases) {
        SCOPED_TRACE(c.command);
        const test::CliRun r = run(with_dir(c.command, dir_.string()));
        expect_one_line_error(r, c.field);
        const std::set<std::string> after = files();
        EXPECT_EQ(after, before) << "a rejected command left files behind";
        for (const std::string& f : after)  // so that one failure does not fail every later case
            if (!before.count(f)) fs::remove_all(dir_ / f);
    }
}

}  // namespace
}  // namespace droptort
