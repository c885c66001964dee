#pragma once
// The build's version and git hash, for provenance in written files and --version.
#include <string>

namespace droptort {

std::string version_string();  // "droptort 0.1.0 (abcdef012345)"

}  // namespace droptort
