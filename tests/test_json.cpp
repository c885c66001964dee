// JSON documents: exact round trips and strict, path-naming rejection of bad input.
#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

using nlohmann::json;

// The message of the InputError that f throws, or "" if none.
template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(Json, MediumRoundTripIsBitExact) {
    const Medium m = test::random_medium(0.55, 21, 0.03);
    const Medium back = medium_from_json(json::parse(medium_to_json(m).dump()));
    ASSERT_EQ(back.grains.size(), m.grains.size());
    for (std::size_t i = 0; i < m.grains.size(); ++i) {
        EXPECT_EQ(back.grains[i].x, m.grains[i].x);
        EXPECT_EQ(back.grains[i].y, m.grains[i].y);
        EXPECT_EQ(back.grains[i].r, m.grains[i].r);
    }
    EXPECT_EQ(back.porosity, m.porosity);  // recomputed from the same grains: same bits
    EXPECT_EQ(back.generator.seed, m.generator.seed);
    EXPECT_EQ(back.generator.nominal_porosity, m.generator.nominal_porosity);
    EXPECT_EQ(medium_to_json(back).dump(), medium_to_json(m).dump());
}

TEST(Json, ParamsRoundTripIsBitExact) {
    SimParams p;
    p.dt = 1.0 / 3.0 * 1e-4;
    p.gravity_x = 0.1;
    p.ks = 19755.123456789012;
    const SimParams q = params_from_json(json::parse(params_to_json(p).dump()));
    EXPECT_EQ(params_to_json(q).dump(), params_to_json(p).dump());
    EXPECT_EQ(q.dt, p.dt);
    EXPECT_EQ(q.ks, p.ks);
}

TEST(Json, PartialParamsKeepDefaults) {
    const SimParams q = params_from_json(json::parse(R"({"dt": 1e-5, "np": 32})"));
    EXPECT_EQ(q.dt, 1e-5);
    EXPECT_EQ(q.np, 32);
    EXPECT_EQ(q.ks, SimParams{}.ks);
}

TEST(Json, HandWrittenMediumNeedsOnlyTheEssentials) {
    const Medium m = medium_from_json(json::parse(R"({"schema": "droptort.medium/1",
        "domain": {"width": 1, "height": 1, "periodic_x": true}, "overlapping": true,
        "grains": [{"x": 0.5, "y": 0.5, "r": 0.1}]})"));
    EXPECT_EQ(m.grains.size(), 1u);
    EXPECT_NEAR(m.porosity, 1.0 - 3.14159265358979 * 0.01, 1e-12);
}

TEST(Json, ResultCarriesTheSchemaFields) {
    const Medium m = test::random_medium(0.7, 1);
    SimOptions opt;
    opt.record_path = true;
    opt.measure_area_ratio = true;
    const double x0[] = {0.5};
    const DropletResult r = simulate_droplets(m, SimParams{}, x0, opt)[0];
    const json j = json::parse(result_to_json(r, m.porosity, SimParams{}).dump());
    EXPECT_EQ(j["schema"], "droptort.result/1");
    EXPECT_EQ(j["tortuosity"].get<double>(), r.tortuosity);
    EXPECT_EQ(j["status"], "exited");
    EXPECT_EQ(j["steps"].get<long>(), r.steps);
    EXPECT_EQ(j["touched_grains"].get<std::vector<int>>(), r.touched_grains);
    EXPECT_EQ(j["path"].size(), r.path.size());
    EXPECT_LE(j["area"]["ratio_min"].get<double>(), 1.0);
    EXPECT_EQ(params_from_json(j["params"]).dt, SimParams{}.dt);
}

TEST(Json, RejectionsNameTheField) {
    const json good = medium_to_json(test::random_medium(0.7, 1));
    json j = good;
    j["grains"][1]["q"] = 1;
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("grains[1].q: unknown key"), std::string::npos);
    j = good;
    j["domain"]["width"] = "1";
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("domain.width: must be a number"), std::string::npos);
    j = good;
    j["grains"][0]["r"] = -0.05;
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("grains[0].r: must be in (0"), std::string::npos);
    j = good;
    j["extra"] = true;
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("extra: unknown key"), std::string::npos);
    j = good;
    j.erase("grains");
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("grains: is required"), std::string::npos);
    j = good;
    j["schema"] = "droptort.medium/2";
    EXPECT_NE(error_of([&] { medium_from_json(j); }).find("schema: must be"), std::string::npos);

    EXPECT_NE(error_of([] { params_from_json(json::parse(R"({"np": 2})")); }).find("np: must be an integer in [3"),
              std::string::npos);
    EXPECT_NE(error_of([] { params_from_json(json::parse(R"({"dt": 0})")); }).find("dt: must be in (0"),
              std::string::npos);
    EXPECT_NE(error_of([] { params_from_json(json::parse(R"({"dtt": 1})")); }).find("dtt: unknown key"),
              std::string::npos);
    EXPECT_NE(error_of([] { params_from_json(json::parse(R"({"np": 20.5})")); }).find("np: must be an integer"),
              std::string::npos);
    EXPECT_NE(error_of([] { params_from_json(json::parse(R"({"gravity": [0]})")); }).find("gravity"),
              std::string::npos);
    EXPECT_NE(error_of([] { params_from_json(json::parse("[1]")); }).find("must be a JSON object"),
              std::string::npos);
}

}  // namespace
}  // namespace droptort
