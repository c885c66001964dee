#include "objectives/chain_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/random_stream.hpp"

namespace droptort {

namespace {

// Random stream of a seed reserved for the encoding's start point.
constexpr std::uint64_t kEncodingStream = 0xe2c0de;
constexpr double kPi = std::numbers::pi;

// Reflects v into [0, L] (a step past 2L folds back through fmod).
double reflect(double v, double L) {
    v = std::fmod(std::abs(v), 2.0 * L);
    return v > L ? 2.0 * L - v : v;
}

}  // namespace

void EncodingSettings::validate(int grains) const {
    if (kind != "none" && kind != "chains")
        throw InputError("encoding.kind", "must be \"none\" or \"chains\" (got \"" + kind + "\")");
    if (kind == "chains" && (chains < 1 || chains > std::max(1, std::min(64, grains))))
        throw InputError("encoding.chains", "must be an integer in [1, min(64, grains) = " +
                                                std::to_string(std::max(1, std::min(64, grains))) + "] (got " +
                                                std::to_string(chains) + ")");
}

nlohmann::json encoding_settings_to_json(const EncodingSettings& s) {
    return {{"kind", s.kind}, {"chains", s.chains}};
}

EncodingSettings encoding_settings_from_json(const nlohmann::json& j, const std::string& path) {
    JsonObject o(j, path);
    EncodingSettings s;
    o.get("kind", s.kind);
    o.get("chains", s.chains);
    o.finish();
    if (s.kind != "none" && s.kind != "chains")
        throw InputError(o.path_of("kind"), "must be \"none\" or \"chains\" (got \"" + s.kind + "\")");
    if (s.chains < 1 || s.chains > 64) throw InputError(o.path_of("chains"), "must be an integer in [1, 64]");
    return s;
}

std::vector<double> decode_chains(const Medium& base, int chains, std::span<const double> p) {
    const std::size_t n = base.grains.size();
    const double W = base.domain.width, H = base.domain.height;
    // Grain counts: shares of n by largest remainder (ties to the earlier chain).
    std::vector<double> w(static_cast<std::size_t>(chains));
    double total = 0.0;
    for (int c = 0; c < chains; ++c) {
        const double v = p[static_cast<std::size_t>(c * kChainParameters + 5)];
        w[static_cast<std::size_t>(c)] = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
        total += w[static_cast<std::size_t>(c)];
    }
    const double scale = total > 1.0 ? 1.0 / total : 1.0;
    std::vector<std::size_t> count(w.size());
    std::vector<double> rest(w.size());
    std::size_t given = 0;
    double wanted = 0.0;
    for (std::size_t c = 0; c < w.size(); ++c) {
        const double share = w[c] * scale * static_cast<double>(n);
        wanted += share;
        count[c] = static_cast<std::size_t>(std::floor(share));
        rest[c] = share - static_cast<double>(count[c]);
        given += count[c];
    }
    const std::size_t taken = std::min(n, static_cast<std::size_t>(std::llround(wanted)));
    while (given < taken) {
        const std::size_t c = static_cast<std::size_t>(std::max_element(rest.begin(), rest.end()) - rest.begin());
        ++count[c];
        rest[c] = -1.0;
        ++given;
    }
    std::vector<double> x(2 * n);
    for (std::size_t g = 0; g < n; ++g) {  // the grains no chain takes stay where they are
        x[2 * g] = base.grains[g].x;
        x[2 * g + 1] = base.grains[g].y;
    }
    std::size_t g = 0;
    for (std::size_t c = 0; c < w.size(); ++c) {
        const double* q = p.data() + c * kChainParameters;
        double px = q[0], py = q[1], dir = q[2];
        const double spacing = q[3], bend = q[4];
        for (std::size_t k = 0; k < count[c]; ++k, ++g) {
            if (k > 0) {
                const double d = spacing * (base.grains[g - 1].r + base.grains[g].r);
                px += d * std::cos(dir);
                py += d * std::sin(dir);
                dir += bend;
            }
            double gx = px;
            if (!base.domain.periodic_x && std::isfinite(gx)) gx = reflect(gx, W);
            x[2 * g] = gx;
            x[2 * g + 1] = std::isfinite(py) ? reflect(py, H) : py;
        }
    }
    return x;
}

EncodedObjective::EncodedObjective(const Objective& inner, const Medium& base, EncodingSettings s,
                                   std::uint64_t seed)
    : inner_(inner), base_(base), s_(std::move(s)) {
    s_.validate(static_cast<int>(base_.grains.size()));
    const double W = base_.domain.width, H = base_.domain.height;
    RandomStream rng(seed, kEncodingStream);
    for (int c = 0; c < s_.chains; ++c) {
        const double lo[kChainParameters] = {0.0, 0.0, -kPi, 0.0, -0.5, 0.0};
        const double hi[kChainParameters] = {W, H, kPi, 1.5, 0.5, 1.0};
        const bool periodic[kChainParameters] = {base_.domain.periodic_x, false, true, false, false, false};
        for (int k = 0; k < kChainParameters; ++k) {
            space_.lower.push_back(lo[k]);
            space_.upper.push_back(hi[k]);
            space_.periodic.push_back(periodic[k]);
            const double u = rng.uniform(lo[k], hi[k]);
            space_.start.push_back(k == 5 ? 0.0 : u);  // weights 0: the given medium
            space_.grain.push_back(-1);
            space_.axis.push_back(-1);
            space_.radius.push_back(0.0);
        }
    }
}

nlohmann::json EncodedObjective::settings() const {
    nlohmann::json j = inner_.settings();
    j["encoding"] = encoding_settings_to_json(s_);
    return j;
}

}  // namespace droptort
