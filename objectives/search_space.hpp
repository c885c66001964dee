#pragma once
// The decision vector of a layout search: grain centres (x0, y0, x1, y1, ...) of a fixed set
// of grains with fixed radii (docs/model.md#objectives-and-search). x is periodic (wrapped), y bounded to [0, H].
#include <span>
#include <vector>

#include "core/medium.hpp"

namespace droptort {

struct SearchSpace {
    std::vector<double> lower, upper;  // box bounds per coordinate
    std::vector<double> start;         // the starting layout
    std::vector<bool> periodic;        // coordinate wraps within [lower, upper)
    std::vector<int> grain;            // grain index each coordinate belongs to (-1: none)
    std::vector<int> axis;             // 0: the coordinate is a grain's x, 1: its y (-1: neither)
    std::vector<double> radius;        // radius of the coordinate's grain (0: none)
    std::size_t size() const { return start.size(); }
};

std::vector<double> layout_of(const Medium& m);
SearchSpace search_space_of(const Medium& m);
// The medium with grain centres from v: x wrapped into [0, W) when periodic (clamped to the
// walls otherwise), y reflected at 0 and H. v.size() must be 2 * grains.
Medium with_layout(const Medium& base, std::span<const double> v);
// The same mapping on the vector itself (what with_layout puts into the medium).
void normalise_layout(const Medium& base, std::span<double> v);

}  // namespace droptort
