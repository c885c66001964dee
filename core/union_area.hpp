#pragma once
// Exact area of a union of discs inside a box, and the porosity it implies.
#include "core/medium.hpp"

namespace droptort {

// Area of (union of grains) ∩ [0,W]×[0,H], with periodic images in x when the domain is
// periodic. Exact up to rounding: a sweep in y whose slabs have a fixed combinatorial
// structure, each integrated in closed form (no raster, no sampling error).
double union_area_in_box(const Medium& medium);

// 1 - union_area_in_box / (W H).
double measured_porosity(const Medium& medium);

}  // namespace droptort
