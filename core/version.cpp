#include "core/version.hpp"

namespace droptort {

std::string version_string() { return std::string("droptort ") + DROPTORT_VERSION + " (" + DROPTORT_GIT_HASH + ")"; }

}  // namespace droptort
