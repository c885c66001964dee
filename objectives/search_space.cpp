#include "objectives/search_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace droptort {

std::vector<double> layout_of(const Medium& m) {
    std::vector<double> v;
    v.reserve(2 * m.grains.size());
    for (const Grain& g : m.grains) {
        v.push_back(g.x);
        v.push_back(g.y);
    }
    return v;
}

SearchSpace search_space_of(const Medium& m) {
    SearchSpace s;
    s.start = layout_of(m);
    for (std::size_t i = 0; i < m.grains.size(); ++i) {
        s.lower.insert(s.lower.end(), {0.0, 0.0});
        s.upper.insert(s.upper.end(), {m.domain.width, m.domain.height});
        s.periodic.insert(s.periodic.end(), {m.domain.periodic_x, false});
        s.grain.insert(s.grain.end(), {static_cast<int>(i), static_cast<int>(i)});
        s.axis.insert(s.axis.end(), {0, 1});
        s.radius.insert(s.radius.end(), {m.grains[i].r, m.grains[i].r});
    }
    return s;
}

void normalise_layout(const Medium& base, std::span<double> v) {
    if (v.size() != 2 * base.grains.size())
        throw std::invalid_argument("layout has " + std::to_string(v.size()) + " coordinates, expected " +
                                    std::to_string(2 * base.grains.size()));
    const double W = base.domain.width, H = base.domain.height;
    for (std::size_t i = 0; i < base.grains.size(); ++i) {
        double& x = v[2 * i];
        double& y = v[2 * i + 1];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;  // left for the objective to reject
        if (base.domain.periodic_x) {
            x -= W * std::floor(x / W);
            if (x >= W) x = 0.0;  // x / W rounded up to the next integer
        } else {
            x = std::clamp(x, 0.0, W);
        }
        // Reflect into [0, H]; a step larger than 2H folds back through fmod.
        y = std::fmod(std::abs(y), 2.0 * H);
        if (y > H) y = 2.0 * H - y;
    }
}

Medium with_layout(const Medium& base, std::span<const double> v) {
    std::vector<double> w(v.begin(), v.end());
    normalise_layout(base, w);
    Medium m = base;
    for (std::size_t i = 0; i < m.grains.size(); ++i) {
        m.grains[i].x = w[2 * i];
        m.grains[i].y = w[2 * i + 1];
    }
    return m;
}

}  // namespace droptort
