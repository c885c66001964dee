#include "core/droplet_recording.hpp"

#include <cmath>
#include <cstring>

namespace droptort {
namespace {

bool same_entry(const GridEntry& a, const GridEntry& b) {
    return std::memcmp(&a.x, &b.x, sizeof(double)) == 0 && std::memcmp(&a.y, &b.y, sizeof(double)) == 0 &&
           std::memcmp(&a.r, &b.r, sizeof(double)) == 0 && std::memcmp(&a.r2, &b.r2, sizeof(double)) == 0 &&
           a.grain == b.grain;
}

}  // namespace

std::vector<std::uint8_t> changed_cells(const GrainGrid& parent, const GrainGrid& child) {
    const std::size_t cells = static_cast<std::size_t>(parent.nx) * static_cast<std::size_t>(parent.ny);
    std::vector<std::uint8_t> changed(cells, 0);
    for (std::size_t c = 0; c < cells; ++c) {
        const int p0 = parent.cell_start[c], p1 = parent.cell_start[c + 1];
        const int c0 = child.cell_start[c], c1 = child.cell_start[c + 1];
        bool same = p1 - p0 == c1 - c0;
        for (int k = 0; same && k < p1 - p0; ++k)
            same = same_entry(parent.entries[static_cast<std::size_t>(p0 + k)], child.entries[static_cast<std::size_t>(c0 + k)]);
        changed[c] = same ? 0 : 1;
    }
    return changed;
}

ChangedCells::ChangedCells(const GrainGrid& parent, const GrainGrid& child) : g_(child) {
    const std::vector<std::uint8_t> changed = changed_cells(parent, child);
    const std::size_t w = static_cast<std::size_t>(g_.nx) + 1;
    sum_.assign(w * (static_cast<std::size_t>(g_.ny) + 1), 0);
    for (int cy = 0; cy < g_.ny; ++cy)
        for (int cx = 0; cx < g_.nx; ++cx) {
            const long v = changed[static_cast<std::size_t>(cy * g_.nx + cx)];
            any_ = any_ || v != 0;
            const std::size_t i = static_cast<std::size_t>(cy + 1) * w + static_cast<std::size_t>(cx + 1);
            sum_[i] = v + sum_[i - 1] + sum_[i - w] - sum_[i - w - 1];
        }
}

long ChangedCells::count(int cx0, int cx1, int cy0, int cy1) const {
    const std::size_t w = static_cast<std::size_t>(g_.nx) + 1;
    const auto at = [&](int cx, int cy) { return sum_[static_cast<std::size_t>(cy) * w + static_cast<std::size_t>(cx)]; };
    return at(cx1 + 1, cy1 + 1) - at(cx0, cy1 + 1) - at(cx1 + 1, cy0) + at(cx0, cy0);
}

// GrainGrid::begin's expressions: monotone non-decreasing in the coordinate, clamped to the grid.
int ChangedCells::column(double xw) const {
    const double fx = xw * g_.inv_cell_w;
    return fx > 0.0 ? (fx < g_.nx ? static_cast<int>(fx) : g_.nx - 1) : 0;
}
int ChangedCells::row(double y) const {
    const double fy = (y - g_.y_lo) * g_.inv_cell_h;
    return fy > 0.0 ? (fy < g_.ny ? static_cast<int>(fy) : g_.ny - 1) : 0;
}

bool ChangedCells::touches(const double* box) const {
    if (!any_) return false;
    const double x0 = box[0], x1 = box[1], y0 = box[2], y1 = box[3];
    if (!(x0 <= x1) || !(y0 <= y1)) return !(x0 > x1 && y0 > y1);  // empty box: none; NaN: assume any
    // Rows: a position outside [y_lo, y_hi) has no candidates; the clamped rows only add cells.
    const int cy0 = row(y0), cy1 = row(y1);
    if (!g_.periodic) return count(column(x0), column(x1), cy0, cy1) > 0;
    // Periodic: a position's frame coordinate is x - W floor(x / W) (collisions.cpp). For x in
    // [x0, x1] the floor lies in [k0, k1] (x * inv_w and floor are monotone); with one value
    // of it the frame coordinate is monotone in x, so its columns lie within the corners'.
    const double W = g_.width, inv_w = 1.0 / W;
    const double k0 = std::floor(x0 * inv_w), k1 = std::floor(x1 * inv_w);
    if (!(k1 - k0 <= 1.0)) return count(0, g_.nx - 1, cy0, cy1) > 0;
    const int c0 = column(x0 - W * k0), c1 = column(x1 - W * k1);
    if (k0 == k1) return count(c0, c1, cy0, cy1) > 0;
    // Two floors: positions with k0 lie at or right of x0's column, those with k1 at or left of x1's.
    return count(c0, g_.nx - 1, cy0, cy1) > 0 || count(0, c1, cy0, cy1) > 0;
}

long resume_step(const DropletRecording& d, const ChangedCells& changed) {
    const long n = static_cast<long>(d.steps.size());
    if (n == 0) return -1;
    for (long j = 1; j < n; ++j)
        if (changed.touches(&d.box[static_cast<std::size_t>(4 * j)])) return j - 1;
    if (d.result && !changed.touches(d.end_box)) return n;
    return n - 1;
}

}  // namespace droptort
