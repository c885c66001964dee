#pragma once
// Random media (docs/model.md#media): overlapping discs (Boolean model) and non-overlapping discs by
// random sequential addition. Each is a plain spec with defaults and a generate function.
#include <cstdint>

#include "core/medium.hpp"

namespace droptort {

struct MediumSpec {
    Domain domain;
    bool overlapping = true;
    // Either a target porosity in (0,1) (grain_count < 0) or an explicit grain count.
    double porosity = 0.7;
    int grain_count = -1;
    double radius = 0.05;      // fixed radius, or the lower end when radius_max > radius
    double radius_max = 0.0;   // > radius: radii uniform in [radius, radius_max]
    double gap_factor = 0.13;  // non-overlapping: minimum surface gap, in units of the radius
    std::uint64_t seed = 1;
    long max_attempts_per_grain = 200000;  // random sequential addition gives up after this

    // Throws InputError naming the bad field and its range.
    void validate() const;
};

// Mean disc area pi E[r^2] of the spec's radius distribution.
double mean_disc_area(const MediumSpec& spec);
// Grain count that gives the target porosity in expectation (Boolean model: N = -ln(phi) A / (pi E[r^2]);
// non-overlapping: N = (1 - phi) A / (pi E[r^2])).
int grain_count_for(const MediumSpec& spec);
// Expected porosity of N grains of the spec.
double nominal_porosity(const MediumSpec& spec, int n);

// Generates the medium with measured porosity. Throws InputError when a non-overlapping
// medium cannot reach the target (the jamming limit of random sequential addition).
Medium generate_medium(const MediumSpec& spec);

}  // namespace droptort
