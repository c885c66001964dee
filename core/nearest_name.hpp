#pragma once
// "Did you mean ...?": the valid name closest to a mistyped one, for the one-line errors of
// unknown keys, flags, subcommands and optimizer names.
#include <string>
#include <vector>

namespace droptort {

// The name of 'valid' nearest to 'given' by edit distance (case-insensitive; a name that
// contains 'given' after a "family:" prefix, as pagmo:cmaes for cmaes, counts as nearest),
// or "" when none is plausibly meant (more than half of the longer name would change).
std::string nearest_name(const std::string& given, const std::vector<std::string>& valid);

// " (did you mean \"x\"?)" or "".
std::string did_you_mean(const std::string& given, const std::vector<std::string>& valid);

// "a, b, c" in the order given.
std::string name_list(const std::vector<std::string>& names);

}  // namespace droptort
