#include "core/media_generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/random_stream.hpp"
#include "core/union_area.hpp"

namespace droptort {
namespace {

double r_hi(const MediumSpec& s) { return s.radius_max > s.radius ? s.radius_max : s.radius; }

// The (real) grain count of a target porosity: Boolean model N = -ln(phi) A / (pi E[r^2]),
// non-overlapping N = (1 - phi) A / (pi E[r^2]).
double expected_grain_count(const MediumSpec& s) {
    const double A = s.domain.width * s.domain.height;
    return s.overlapping ? -std::log(s.porosity) * A / mean_disc_area(s) : (1.0 - s.porosity) * A / mean_disc_area(s);
}

}  // namespace

void MediumSpec::validate() const {
    const double W = domain.width, H = domain.height;
    if (!(std::isfinite(W) && W > 0.0 && W <= 1e6))
        throw InputError("width", "must be in (0, 1e6] (got " + number_text(W) + ")");
    if (!(std::isfinite(H) && H > 0.0 && H <= 1e6))
        throw InputError("height", "must be in (0, 1e6] (got " + number_text(H) + ")");
    if (grain_count < 0 && !(porosity > 0.0 && porosity < 1.0))
        throw InputError("porosity", "must be in (0, 1) (got " + number_text(porosity) + ")");
    const std::string max_grains = std::to_string(kMaxGrains);
    if (grain_count > kMaxGrains)
        throw InputError("count", "must be in [0, " + max_grains + "] (got " + std::to_string(grain_count) + ")");
    const double half = 0.5 * std::min(W, H);
    if (!(std::isfinite(radius) && radius > 0.0 && radius < half))
        throw InputError("radius", "must be in (0, " + number_text(half) + ") (got " + number_text(radius) + ")");
    if (radius_max != 0.0 && !(std::isfinite(radius_max) && radius_max >= radius && radius_max < half))
        throw InputError("radius_max", "must be 0 or in [radius, " + number_text(half) + ") (got " +
                                           number_text(radius_max) + ")");
    if (grain_count < 0) {
        // The count a porosity asks for, before any int conversion (a tiny porosity or radius
        // would ask for more grains than memory holds).
        const double n = expected_grain_count(*this);
        if (!(n <= kMaxGrains))
            throw InputError("porosity", "needs " + number_text(std::round(n)) + " grains of this radius, at most " +
                                             max_grains + " are allowed: raise the porosity or the radius");
    }
    if (!(std::isfinite(gap_factor) && gap_factor >= 0.0 && gap_factor <= 10.0))
        throw InputError("gap", "must be in [0, 10] (got " + number_text(gap_factor) + ")");
    if (max_attempts_per_grain < 1)
        throw InputError("max_attempts_per_grain", "must be >= 1");
}

double mean_disc_area(const MediumSpec& s) {
    const double a = s.radius, b = r_hi(s);
    return std::numbers::pi * (a * a + a * b + b * b) / 3.0;  // pi E[r^2], r ~ U[a, b]
}

int grain_count_for(const MediumSpec& s) {
    if (s.grain_count >= 0) return s.grain_count;
    return static_cast<int>(std::lround(expected_grain_count(s)));
}

double nominal_porosity(const MediumSpec& s, int n) {
    const double cover = n * mean_disc_area(s) / (s.domain.width * s.domain.height);
    return s.overlapping ? std::exp(-cover) : 1.0 - cover;
}

Medium generate_medium(const MediumSpec& spec) {
    spec.validate();
    const int n = grain_count_for(spec);
    Medium m;
    m.domain = spec.domain;
    m.overlapping = spec.overlapping;
    const double W = spec.domain.width, H = spec.domain.height;
    const double rmin = spec.radius, rmax = r_hi(spec);
    // Stream 0 of the seed draws the medium; other streams are left to droplet starts.
    RandomStream rng(spec.seed, 0);
    auto draw_radius = [&] { return rmax > rmin ? rng.uniform(rmin, rmax) : rmin; };
    m.grains.reserve(static_cast<std::size_t>(n));
    if (spec.overlapping) {
        for (int i = 0; i < n; ++i) {
            Grain g;
            g.x = rng.uniform(0.0, W);
            g.y = rng.uniform(0.0, H);
            g.r = draw_radius();
            m.grains.push_back(g);
        }
    } else {
        // Random sequential addition with a minimum surface gap of gap_factor * (mean radius
        // of the pair); without periodicity grains also keep inside the side walls.
        for (int i = 0; i < n; ++i) {
            const double r = draw_radius();
            bool placed = false;
            for (long attempt = 0; attempt < spec.max_attempts_per_grain && !placed; ++attempt) {
                Grain g{rng.uniform(0.0, W), rng.uniform(0.0, H), r};
                if (!spec.domain.periodic_x && (g.x < r || g.x > W - r)) continue;
                placed = true;
                for (const Grain& o : m.grains) {
                    double dx = g.x - o.x;
                    if (spec.domain.periodic_x) dx -= W * std::round(dx / W);
                    const double dy = g.y - o.y;
                    const double min_d = g.r + o.r + spec.gap_factor * 0.5 * (g.r + o.r);
                    if (dx * dx + dy * dy < min_d * min_d) {
                        placed = false;
                        break;
                    }
                }
                if (placed) m.grains.push_back(g);
            }
            if (!placed) {
                throw InputError(
                    "porosity",
                    "non-overlapping grains cannot reach porosity " + number_text(spec.porosity) +
                        ": random sequential addition placed only " + std::to_string(i) + " of " +
                        std::to_string(n) + " grains (gap " + number_text(spec.gap_factor) +
                        " r; jamming limits the coverage near 0.547/(1+gap/2)^2), try a larger porosity");
            }
        }
    }
    m.porosity = measured_porosity(m);
    m.generator.kind = spec.overlapping ? "overlapping" : "non-overlapping";
    m.generator.seed = spec.seed;
    m.generator.target_porosity = spec.grain_count < 0 ? spec.porosity : 0.0;
    m.generator.nominal_porosity = nominal_porosity(spec, n);
    m.generator.radius_min = rmin;
    m.generator.radius_max = rmax;
    m.generator.gap_factor = spec.overlapping ? 0.0 : spec.gap_factor;
    return m;
}

}  // namespace droptort
