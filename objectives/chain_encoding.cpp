#include "objectives/chain_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/random_stream.hpp"
#include "core/union_area.hpp"
#include "objectives/search_space.hpp"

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
    if (kind != "none" && kind != "chains" && kind != "ramps")
        throw InputError("encoding.kind", "must be \"none\", \"chains\" or \"ramps\" (got \"" + kind + "\")");
    if (kind != "none" && (chains < 1 || chains > std::max(1, std::min(64, grains))))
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
    if (s.kind != "none" && s.kind != "chains" && s.kind != "ramps")
        throw InputError(o.path_of("kind"), "must be \"none\", \"chains\" or \"ramps\" (got \"" + s.kind + "\")");
    if (s.chains < 1 || s.chains > 64) throw InputError(o.path_of("chains"), "must be an integer in [1, 64]");
    return s;
}

namespace {

// Grain counts of the chains: shares of n by largest remainder (ties to the earlier chain).
// The weight is parameter 'weight_at' of each chain's 'per_chain'.
std::vector<std::size_t> chain_counts(std::size_t n, int chains, int per_chain, int weight_at,
                                      std::span<const double> p) {
    std::vector<double> w(static_cast<std::size_t>(chains));
    double total = 0.0;
    for (int c = 0; c < chains; ++c) {
        const double v = p[static_cast<std::size_t>(c * per_chain + weight_at)];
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
    return count;
}

double largest_radius(const Medium& base) {
    double r = 0.0;
    for (const Grain& g : base.grains) r = std::max(r, g.r);
    return r;
}

// The height y of a grain of radius r laid on a line of centres, raised so that its top lies
// where the tallest grain's would: the tops of unequal grains on the line. Equal radii are left
// exactly as they were (y itself, not y + 0).
double raised_to_top(double y, double r, double tallest) { return r != tallest ? y + (tallest - r) : y; }

// Centre distance of consecutive grains whose radii sum to 'touching': 'spacing' times it, raised
// so that their surfaces keep at least min_gap apart when min_gap > 0.
double centre_distance(double spacing, double touching, double min_gap) {
    return min_gap > 0.0 ? std::max(spacing * touching, touching + min_gap) : spacing * touching;
}

// Lays count[c] consecutive grains (from grain 'first' on, in index order) along each chain;
// q(c) gives chain c's x, y, angle, spacing and bend. The other grains keep their given place.
// Returns the layout; 'first_of' receives each chain's first grain index.
// Consecutive grains' surfaces keep at least min_gap apart (the spacing is raised to it).
// With grains of unequal radii a straight line of centres is a line of bumps and dips: a small
// grain between large ones leaves a dip that traps a rolling droplet. 'align_tops' lays the
// grains' tops on the line instead (raised_to_top).
template <class ChainParameters>
std::vector<double> lay_chains(const Medium& base, const std::vector<std::size_t>& count, ChainParameters q,
                               std::vector<std::size_t>* first_of = nullptr, double min_gap = 0.0,
                               bool align_tops = false) {
    const double top = align_tops ? largest_radius(base) : 0.0;
    const std::size_t n = base.grains.size();
    const double W = base.domain.width, H = base.domain.height;
    std::vector<double> x(2 * n);
    for (std::size_t g = 0; g < n; ++g) {  // the grains no chain takes stay where they are
        x[2 * g] = base.grains[g].x;
        x[2 * g + 1] = base.grains[g].y;
    }
    std::size_t g = 0;
    for (std::size_t c = 0; c < count.size(); ++c) {
        if (first_of) first_of->push_back(g);
        const auto [x0, y0, angle, spacing, bend] = q(c);
        double px = x0, py = y0, dir = angle;
        for (std::size_t k = 0; k < count[c]; ++k, ++g) {
            if (k > 0) {
                const double touching = base.grains[g - 1].r + base.grains[g].r;
                const double d = centre_distance(spacing, touching, min_gap);
                px += d * std::cos(dir);
                py += d * std::sin(dir);
                dir += bend;
            }
            double gx = px;
            const double gy = align_tops ? raised_to_top(py, base.grains[g].r, top) : py;
            if (!base.domain.periodic_x && std::isfinite(gx)) gx = reflect(gx, W);
            x[2 * g] = gx;
            x[2 * g + 1] = std::isfinite(gy) ? reflect(gy, H) : gy;
        }
    }
    return x;
}

// The ramps' porosity repair (see the header), for chains of count[c] grains from grain first[c]
// on in layout x: hide the longest chain's last visible grain under its first, step by step,
// until the layout covers no more of the box than the floor allows.
std::vector<double> repair_porosity(const Medium& base, std::vector<double> x, const std::vector<std::size_t>& count,
                                    const std::vector<std::size_t>& first, double porosity_floor) {
    // The porosity is the objective's own (with_layout wraps and reflects as the objective does).
    // Hiding a grain inside an equal one never adds area, so the porosity after k steps does not
    // decrease with k, and the fewest steps are found by bisection (a fine medium has hundreds
    // of grains); with unequal radii the bisection still ends at a step count that meets the
    // floor. Non-finite parameters are left for the objective to reject.
    const auto hidden = [&](std::size_t k) {
        std::vector<std::size_t> visible = count;
        std::vector<double> h = x;
        for (std::size_t step = 0; step < k; ++step) {
            const std::size_t c =
                static_cast<std::size_t>(std::max_element(visible.begin(), visible.end()) - visible.begin());
            if (visible[c] <= 1) break;  // every chain is one grain: nothing more to hide
            --visible[c];
            const std::size_t g = first[c] + visible[c], head = first[c];
            h[2 * g] = h[2 * head];
            h[2 * g + 1] = h[2 * head + 1];
        }
        return h;
    };
    const auto porosity = [&](const std::vector<double>& h) { return measured_porosity(with_layout(base, h)); };
    const double phi = porosity(x);
    if (!(phi < porosity_floor)) return x;  // also a NaN: nothing to repair
    std::size_t lo = 0, hi = 0;  // porosity(hidden(lo)) < floor <= porosity(hidden(hi)), if any
    for (std::size_t c : count) hi += c;
    if (porosity(hidden(hi)) < porosity_floor) return hidden(hi);  // as far as hiding goes
    while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        (porosity(hidden(mid)) < porosity_floor ? lo : hi) = mid;
    }
    return hidden(hi);
}

double mean_radius(const Medium& base) {
    double r = 0.0;
    for (const Grain& g : base.grains) r += g.r / static_cast<double>(base.grains.size());
    return r;
}

// The first grain after the first one whose centre is below the bottom (further than its radius
// from it): the grains before it are the visible prefix of a layout laid from the top down.
std::size_t visible_prefix(const Medium& base, const std::vector<double>& x) {
    for (std::size_t g = 1; g < base.grains.size(); ++g)
        if (x[2 * g + 1] < base.grains[g].r) return g;
    return base.grains.size();
}

// Grains from 'visible' on hidden under the first, where they add no area; then, unless they are
// kept apart (min_gap > 0: a hidden grain would sit on another), the porosity repaired as the
// ramps' over the visible prefix.
std::vector<double> hide_and_repair(const Medium& base, std::vector<double> x, std::size_t visible,
                                    double porosity_floor, double min_gap) {
    for (std::size_t g = visible; g < base.grains.size(); ++g) {
        x[2 * g] = x[0];
        x[2 * g + 1] = x[1];
    }
    if (min_gap > 0.0) return x;
    return repair_porosity(base, std::move(x), {visible}, {0}, porosity_floor);
}

struct ChainGeometry {
    double x, y, angle, spacing, bend;
};

}  // namespace

double ramp_porosity_floor(const Objective& objective, const Medium& base) {
    std::vector<double> x;
    for (const Grain& g : base.grains) x.insert(x.end(), {g.x, g.y});
    // constraint() is |phi - phi0| - tol, so at the given layout itself it is -tol. The margin
    // keeps a repaired layout clear of the band's edge.
    return measured_porosity(base) + objective.constraint(x) + 1e-9;
}

int encoding_parameters(const std::string& kind) { return kind == "ramps" ? kRampParameters : kChainParameters; }

std::vector<double> decode_chains(const Medium& base, int chains, std::span<const double> p) {
    const auto count = chain_counts(base.grains.size(), chains, kChainParameters, 5, p);
    return lay_chains(base, count, [&](std::size_t c) {
        const double* q = p.data() + c * kChainParameters;
        return ChainGeometry{q[0], q[1], q[2], q[3], q[4]};
    });
}

std::vector<double> decode_ramps(const Medium& base, int ramps, std::span<const double> p, double porosity_floor,
                                 double min_gap) {
    std::vector<std::size_t> count = chain_counts(base.grains.size(), ramps, kRampParameters, 4, p);
    std::vector<std::size_t> first;
    std::vector<double> x = lay_chains(
        base, count,
        [&](std::size_t c) {
            const double* q = p.data() + c * kRampParameters;
            return ChainGeometry{q[0], q[1], q[2], q[3], 0.0};
        },
        &first, min_gap, true);
    // Grains kept apart cover what the start's cover: no porosity to repair (and a hidden
    // grain would sit on another).
    if (min_gap > 0.0) return x;
    return repair_porosity(base, std::move(x), count, first, porosity_floor);
}

EncodedObjective::EncodedObjective(const Objective& inner, const Medium& base, EncodingSettings s,
                                   std::uint64_t seed)
    : inner_(inner), base_(base), s_(std::move(s)) {
    s_.validate(static_cast<int>(base_.grains.size()));
    const double W = base_.domain.width, H = base_.domain.height;
    RandomStream rng(seed, kEncodingStream);
    const bool ramps = s_.kind == "ramps";
    if (ramps) porosity_floor_ = ramp_porosity_floor(inner_, base_);
    const int per = encoding_parameters(s_.kind);
    for (int c = 0; c < s_.chains; ++c) {
        const double chain_lo[kChainParameters] = {0.0, 0.0, -kPi, 0.0, -0.5, 0.0};
        const double chain_hi[kChainParameters] = {W, H, kPi, 1.5, 0.5, 1.0};
        const bool chain_periodic[kChainParameters] = {base_.domain.periodic_x, false, true, false, false, false};
        const double ramp_lo[kRampParameters] = {0.0, 0.0, -kPi, 0.5, 0.0};
        const double ramp_hi[kRampParameters] = {W, H, 0.0, 1.5, 1.0};
        const bool ramp_periodic[kRampParameters] = {base_.domain.periodic_x, false, false, false, false};
        for (int k = 0; k < per; ++k) {
            const double lo = ramps ? ramp_lo[k] : chain_lo[k], hi = ramps ? ramp_hi[k] : chain_hi[k];
            space_.lower.push_back(lo);
            space_.upper.push_back(hi);
            space_.periodic.push_back(ramps ? ramp_periodic[k] : chain_periodic[k]);
            const double u = rng.uniform(lo, hi);
            space_.start.push_back(k == per - 1 ? 0.0 : u);  // weights 0: the given medium
            space_.grain.push_back(-1);
            space_.axis.push_back(-1);
            space_.radius.push_back(0.0);
        }
    }
}

std::vector<double> EncodedObjective::decode(std::span<const double> p) const {
    if (s_.kind == "ramps") return decode_ramps(base_, s_.chains, p, porosity_floor_, inner_.min_gap());
    return decode_chains(base_, s_.chains, p);
}

nlohmann::json EncodedObjective::settings() const {
    nlohmann::json j = inner_.settings();
    j["encoding"] = encoding_settings_to_json(s_);
    return j;
}

SwitchbackBox switchback_box(double height) {
    return {{0.5 * height, 0.0, 0.8, 0.05, 0.0, 0.0}, {height, 0.3, 1.4, 0.45, 1.0, 1.0}};
}

std::vector<double> decode_switchbacks(const Medium& base, std::span<const double> p, double porosity_floor,
                                       double min_gap) {
    const std::size_t n = base.grains.size();
    const double W = base.domain.width;
    const double y0 = p[0], slope = p[1], spacing = p[2], gap = p[3] * W;
    // Lays every grain with 'drop' between the legs; returns the turns and the last grain's
    // clearance above the bottom (negative: it is below). Where the legs turn does not depend on
    // the drop, so a first pass with none measures the height the legs leave free.
    std::vector<double> x(2 * n);
    const double top = largest_radius(base);  // the legs' tops on their lines, as the ramps'
    const auto lay = [&](double drop, int& turns) {
        bool right = p[5] < 0.5;
        double px = 0.0, py = 0.0;
        turns = 0;
        for (std::size_t g = 0; g < n; ++g) {
            const double r = base.grains[g].r;
            if (g == 0) {
                px = right ? r : W - r;
                py = y0;
            } else {
                const double touching = base.grains[g - 1].r + r;
                const double d = centre_distance(spacing, touching, min_gap);
                const double nx = px + (right ? 1.0 : -1.0) * d * std::cos(slope);
                if (right ? nx + r > W - gap : nx - r < gap) {
                    // The next leg: against the wall this one ran towards, below this one's end.
                    right = !right;
                    px = right ? r : W - r;
                    py -= touching + std::max(drop, min_gap);  // clear of the leg above, by min_gap too
                    ++turns;
                } else {
                    px = nx;
                    py -= d * std::sin(slope);
                }
            }
            x[2 * g] = px;
            x[2 * g + 1] = raised_to_top(py, r, top);
        }
        return n > 0 ? x[2 * n - 1] - base.grains[n - 1].r : 0.0;
    };
    int turns = 0;
    const double free = lay(0.0, turns);
    // (1 - 1e-9): with the whole free height taken the last grain stays on, not under, the bottom.
    lay(turns > 0 && free > 0.0 ? p[4] * (1.0 - 1e-9) * free / turns : 0.0, turns);
    // Grains below the bottom (the legs did not fit): hidden under the first, and the ones after
    // the first such grain too, so that the visible ones are a prefix; kept apart (min_gap > 0),
    // nothing more is hidden (see decode_ramps).
    const std::size_t visible = visible_prefix(base, x);
    return hide_and_repair(base, std::move(x), visible, porosity_floor, min_gap);
}

ThickSwitchbackBox thick_switchback_box(double height) {
    return {{0.8 * height, 0.0, 0.8, 0.05, 2.0, 0.0, 0.5}, {height, 0.15, 1.2, 0.3, 8.0 - 1e-9, 1.0, 2.5}};
}

std::vector<double> decode_thick_switchbacks(const Medium& base, std::span<const double> p, double porosity_floor,
                                             double min_gap) {
    const std::size_t n = base.grains.size();
    const double W = base.domain.width;
    const double y0 = p[0], slope = p[1], gap = p[3] * W;
    const std::size_t legs = std::isfinite(p[4]) ? static_cast<std::size_t>(std::clamp(std::floor(p[4]), 1.0, 1e6)) : 1;
    const double r = mean_radius(base);
    const double along = centre_distance(p[2], 2.0 * r, min_gap);
    const double across = along * std::sqrt(3.0) / 2.0;
    const double channel = std::max(p[6] * 2.0 * r, min_gap);
    // A leg's grains, its columns across the width (the shifted rows reach half a grain further)
    // and the rows they need.
    const std::size_t per_leg = (n + legs - 1) / legs;
    const double span = W - gap - 2.0 * r - 0.5 * along;
    const std::size_t columns = span > 0.0 ? 1 + static_cast<std::size_t>(span / (along * std::cos(slope))) : 1;
    const std::size_t rows = std::max<std::size_t>(1, (per_leg + columns - 1) / columns);
    const double half = rows > 1 ? 0.5 * along : 0.0;
    const double thickness = static_cast<double>(rows - 1) * across + 2.0 * r;
    std::vector<double> x(2 * n);
    const double tallest = largest_radius(base);  // the top rows' tops on their lines
    bool right = p[5] < 0.5;
    double top = y0;  // the current leg's top row at its wall
    for (std::size_t g = 0; g < n; ++g) {
        const std::size_t leg = g / per_leg, i = g % per_leg;
        if (i == 0 && leg > 0) {
            // Below the last leg's lowest point (its far end), by its thickness and the channel.
            const std::size_t last_columns = (per_leg + rows - 1) / rows;
            top -= static_cast<double>(last_columns - 1) * along * std::sin(slope) + thickness + channel;
            right = !right;
        }
        const std::size_t col = i / rows, row = i % rows;
        const double shift = row % 2 ? half : 0.0;
        const double s = static_cast<double>(col) * along + shift;
        x[2 * g] = right ? r + s * std::cos(slope) : W - r - s * std::cos(slope);
        const double y = top - s * std::sin(slope) - static_cast<double>(row) * across;
        x[2 * g + 1] = row == 0 ? raised_to_top(y, base.grains[g].r, tallest) : y;
    }
    const std::size_t visible = visible_prefix(base, x);
    return hide_and_repair(base, std::move(x), visible, porosity_floor, min_gap);
}

ThickRampBox thick_ramp_box(double width, double height) {
    return {{0.0, 0.5 * height, 0.0, 0.8, 1.0, 0.5}, {width, height, 1.0, 1.3, 6.0 - 1e-9, 4.0}};
}

std::vector<double> decode_thick_ramp(const Medium& base, std::span<const double> p, double porosity_floor,
                                      double min_gap) {
    const std::size_t n = base.grains.size();
    const double W = base.domain.width;
    const std::size_t layers =
        std::isfinite(p[4]) ? static_cast<std::size_t>(std::clamp(std::floor(p[4]), 1.0, 64.0)) : 1;
    const double r = mean_radius(base);
    const double along = centre_distance(p[3], 2.0 * r, min_gap);
    // Hexagonal rows, sqrt(3)/2 of the along distance apart: with min_gap, grains of adjacent
    // rows (half a step along, that far across) are then `along` apart too.
    const double across = along * std::sqrt(3.0) / 2.0;
    // One winding per width, the next winding's top row `channel` below this one's bottom row.
    const double pitch = static_cast<double>(layers - 1) * across + 2.0 * r + std::max(p[5] * 2.0 * r, min_gap);
    const double slope = std::atan2(pitch, W);
    const double side = p[2] < 0.5 ? 1.0 : -1.0;
    const double ux = side * std::cos(slope), uy = -std::sin(slope);
    const double nx = -side * std::sin(slope), ny = -std::cos(slope);  // down, across the ramp
    std::vector<double> x(2 * n);
    const double tallest = largest_radius(base);
    for (std::size_t g = 0; g < n; ++g) {
        const std::size_t col = g / layers, row = g % layers;
        const double s = static_cast<double>(col) * along + (row % 2 ? 0.5 * along : 0.0);
        // The top row's tops on its line (raised across the ramp), as a one-row ramp's.
        const double t = row == 0 && base.grains[g].r != tallest ? base.grains[g].r - tallest
                                                                 : static_cast<double>(row) * across;
        x[2 * g] = p[0] + s * ux + t * nx;
        x[2 * g + 1] = p[1] + s * uy + t * ny;
    }
    // What goes below the bottom is hidden under the first grain, the grains after it too.
    const std::size_t visible = visible_prefix(base, x);
    return hide_and_repair(base, std::move(x), visible, porosity_floor, min_gap);
}

double one_row_channel(const Medium& base, double porosity_floor) {
    const std::size_t n = base.grains.size();
    if (n == 0) return 1e300;
    const double W = base.domain.width, H = base.domain.height;
    const double r = mean_radius(base);
    const double visible = std::min(static_cast<double>(n), (1.0 - porosity_floor) * W * H / (std::numbers::pi * r * r));
    const double windings = 2.0 * r * visible / W;
    return (H / std::max(windings, 1.0) - 2.0 * r) / (2.0 * r);
}

}  // namespace droptort
