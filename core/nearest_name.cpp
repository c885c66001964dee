#include "core/nearest_name.hpp"

#include <algorithm>
#include <cctype>

namespace droptort {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Levenshtein distance with unit costs.
std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string nearest_name(const std::string& given, const std::vector<std::string>& valid) {
    const std::string g = lower(given);
    std::string best;
    std::size_t best_d = std::string::npos, best_len = 0;
    for (const std::string& v : valid) {
        const std::string n = lower(v);
        std::size_t d = edit_distance(g, n), len = n.size();
        // "cmaes" for "pagmo:cmaes", "LN_COBYLA" for "nlopt:LN_COBYLA": the name after a prefix.
        if (const auto colon = n.find(':'); colon != std::string::npos) {
            const std::string tail = n.substr(colon + 1);
            if (const std::size_t dt = edit_distance(g, tail); dt < d) {
                d = dt;
                len = tail.size();
            }
        }
        if (d < best_d) {
            best_d = d;
            best_len = len;
            best = v;
        }
    }
    // A name of which more than half would change is no suggestion.
    return !best.empty() && 2 * best_d <= std::max(g.size(), best_len) ? best : "";
}

std::string did_you_mean(const std::string& given, const std::vector<std::string>& valid) {
    const std::string n = nearest_name(given, valid);
    return n.empty() ? "" : " (did you mean \"" + n + "\"?)";
}

std::string name_list(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

}  // namespace droptort
