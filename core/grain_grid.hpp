#pragma once
// Uniform-grid broadphase over the grains (docs/model.md#media): each cell pre-lists every grain (and
// periodic image) whose disc comes within one maximum radius of the cell, so a point's
// candidates are one cell's list and collision cost does not grow with the grain count.
#include <vector>

#include "core/medium.hpp"

namespace droptort {

// Cells per side at most (1024 x 1024 cells: a few MB of lists even for tiny grains).
inline constexpr int kMaxGridCells = 1024;

// One grain or periodic image, in the frame x ∈ [0, W). 40 bytes, read in the hot loop.
struct GridEntry {
    double x, y;  // centre, image-shifted
    double r, r2; // radius and its square (the containment test)
    int grain;    // index into Medium::grains
};

struct GrainGrid {
    double width = 1.0;
    bool periodic = true;
    double y_lo = 0.0, y_hi = 0.0;  // outside [y_lo, y_hi) no point can touch a grain
    int nx = 0, ny = 0;
    double inv_cell_w = 0.0, inv_cell_h = 0.0;
    std::vector<int> cell_start;     // nx*ny + 1 offsets into entries
    std::vector<GridEntry> entries;  // per cell, ascending grain index, images in shift order
    std::vector<GridEntry> all;      // every grain and image: the brute-force reference path

    // Candidates for a point at (xw, y) with xw in the [0, W) frame; empty above and below.
    const GridEntry* begin(double xw, double y, const GridEntry*& end) const {
        if (!(y >= y_lo && y < y_hi) || nx == 0) {
            end = nullptr;
            return nullptr;
        }
        // Clamped before the conversion: a NaN or huge coordinate has no int (undefined
        // behaviour); it lands in an edge cell, as the batch kernel assumes.
        const double fx = xw * inv_cell_w, fy = (y - y_lo) * inv_cell_h;
        const int cx = fx > 0.0 ? (fx < nx ? static_cast<int>(fx) : nx - 1) : 0;
        const int cy = fy > 0.0 ? (fy < ny ? static_cast<int>(fy) : ny - 1) : 0;
        const int c = cy * nx + cx;
        end = entries.data() + cell_start[static_cast<std::size_t>(c) + 1];
        return entries.data() + cell_start[static_cast<std::size_t>(c)];
    }
};

GrainGrid build_grain_grid(const Medium& medium);

}  // namespace droptort
