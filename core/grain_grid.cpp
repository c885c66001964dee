#include "core/grain_grid.hpp"

#include <algorithm>
#include <cmath>

namespace droptort {

GrainGrid build_grain_grid(const Medium& medium) {
    GrainGrid g;
    const double W = medium.domain.width, H = medium.domain.height;
    g.width = W;
    g.periodic = medium.domain.periodic_x;
    const double rmax = medium.max_radius();
    // Every grain and image in ascending grain index, shifts in the order -W, 0, +W. The
    // grid's cell lists keep this order, so the grid and brute-force paths resolve a point's
    // contacts in the same sequence with the same arithmetic.
    for (std::size_t i = 0; i < medium.grains.size(); ++i) {
        const Grain& gr = medium.grains[i];
        for (double shift : {-W, 0.0, W}) {
            if (shift != 0.0 && !g.periodic) continue;
            const double x = gr.x + shift;
            if (x + gr.r < 0.0 || x - gr.r > W) continue;  // image never reaches the frame
            g.all.push_back({x, gr.y, gr.r, gr.r * gr.r, static_cast<int>(i)});
        }
    }
    if (medium.grains.empty()) return g;
    g.y_lo = -rmax;
    g.y_hi = H + rmax;
    // Cells about one maximum radius wide: a grain spans at most 3x3 of them. Tiny grains in a
    // wide box would ask for billions of cells: at most kMaxGridCells per side (wider cells
    // list more grains each and give the same contacts).
    auto cells_along = [rmax](double length) {
        return std::max(1, static_cast<int>(std::min(std::floor(length / rmax), double(kMaxGridCells))));
    };
    g.nx = cells_along(W);
    g.ny = cells_along(g.y_hi - g.y_lo);
    const double cw = W / g.nx, ch = (g.y_hi - g.y_lo) / g.ny;
    g.inv_cell_w = 1.0 / cw;
    g.inv_cell_h = 1.0 / ch;
    // A cell lists an entry whose disc comes within 'reach' of the cell: a point projected
    // out of one grain (by at most rmax) still finds the next grain it lands in.
    const double reach = rmax;
    std::vector<std::vector<GridEntry>> cells(static_cast<std::size_t>(g.nx * g.ny));
    for (const GridEntry& e : g.all) {
        const double r = e.r + reach;
        const int x0 = std::max(0, static_cast<int>(std::floor((e.x - r) / cw)));
        const int x1 = std::min(g.nx - 1, static_cast<int>(std::floor((e.x + r) / cw)));
        const int y0 = std::max(0, static_cast<int>(std::floor((e.y - r - g.y_lo) / ch)));
        const int y1 = std::min(g.ny - 1, static_cast<int>(std::floor((e.y + r - g.y_lo) / ch)));
        for (int cy = y0; cy <= y1; ++cy) {
            for (int cx = x0; cx <= x1; ++cx) {
                const double lx = cx * cw, ly = g.y_lo + cy * ch;
                const double qx = std::clamp(e.x, lx, lx + cw) - e.x;
                const double qy = std::clamp(e.y, ly, ly + ch) - e.y;
                if (qx * qx + qy * qy <= r * r) cells[static_cast<std::size_t>(cy * g.nx + cx)].push_back(e);
            }
        }
    }
    g.cell_start.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) {
        g.cell_start[c + 1] = g.cell_start[c] + static_cast<int>(cells[c].size());
        g.entries.insert(g.entries.end(), cells[c].begin(), cells[c].end());
    }
    return g;
}

}  // namespace droptort
