#pragma once
// The flags that describe a generated medium, shared by `generate` and `simulate`.
#include <CLI/CLI.hpp>

#include "core/media_generators.hpp"

namespace droptort {

struct MediumFlags {
    MediumSpec spec;
    double porosity = -1.0;  // -1: not given
    int count = -1;
    bool non_overlapping = false;
    bool walls = false;

    void add_to(CLI::App& cmd, bool porosity_help_required);
    // The spec the flags describe; throws InputError naming the flag on bad values.
    MediumSpec resolve() const;
    // The generated medium; generator failures (unreachable porosity) name the flag too.
    Medium generate() const;
};

}  // namespace droptort
