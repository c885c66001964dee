#include "search/eval_record.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/input_error.hpp"
#include "core/json_object.hpp"

namespace droptort {

std::uint64_t hash_candidate(std::span<const double> x) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the doubles' bytes
    for (double v : x) {
        unsigned char b[sizeof(double)];
        std::memcpy(b, &v, sizeof b);
        for (unsigned char c : b) {
            h ^= c;
            h *= 1099511628211ull;
        }
    }
    return h;
}

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
// A number, or null for NaN / infinity (as written by num).
double num_of(const nlohmann::json& j, const std::string& path) { return j.is_null() ? NAN : json_double(j, path); }
}  // namespace

nlohmann::json record_to_json(const EvalRecord& r) {
    const Evaluation& e = r.e;
    return {{"i", r.index},  {"s", r.stream},         {"l", r.local},         {"w", r.wall},
            {"h", r.hash},   {"best", num(r.best)},   {"v", num(e.value)},    {"f", num(e.fitness)},
            {"ok", e.feasible}, {"st", e.status},     {"T", num(e.tortuosity)}, {"phi", num(e.porosity)},
            {"vio", num(e.violation)}, {"sf", e.stuck_fraction}, {"fl", e.failed}, {"n", e.steps},
            {"tg", e.touched_grains}};
}

EvalRecord record_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    EvalRecord r;
    auto d = [&](const char* k) { return num_of(o.need(k), o.path_of(k)); };
    o.get("i", r.index);
    o.get("s", r.stream);
    o.get("l", r.local);
    o.get("w", r.wall);
    o.get("h", r.hash);
    r.best = d("best");
    r.e.value = d("v");
    r.e.fitness = d("f");
    o.get("ok", r.e.feasible);
    o.get("st", r.e.status);
    r.e.tortuosity = d("T");
    r.e.porosity = d("phi");
    r.e.violation = d("vio");
    o.get("sf", r.e.stuck_fraction);
    o.get("fl", r.e.failed);
    o.get("n", r.e.steps);
    const nlohmann::json& tg = o.need("tg");
    if (!tg.is_array()) throw InputError(o.path_of("tg"), "must be an array of grain indices");
    for (std::size_t i = 0; i < tg.size(); ++i)
        r.e.touched_grains.push_back(static_cast<int>(
            json_integer(tg[i], o.path_of("tg") + "[" + std::to_string(i) + "]", 0, std::numeric_limits<int>::max())));
    o.finish();
    return r;
}

}  // namespace droptort
