#pragma once
/// \file
/// Recorded droplets, so that the droplets of a medium that differs from a recorded one in a
/// few grains resume where they could first have met a changed grain instead of starting
/// again (the grain-wise moves of a local search). Exact: a resumed droplet's result is
/// simulate_droplet's bit for bit.
///
/// The rule, and why it is exact. The kernel resolves a point's collisions against the
/// candidate list of one grid cell, the cell of the point's position before its collisions
/// (GrainGrid::begin); nothing else of the grains enters a step. A recording keeps, every
/// DropletGroup::record_every steps of a droplet, its whole state (a snapshot) and the box of
/// those positions over the steps since the previous snapshot. Take a child medium whose grid has the same
/// geometry, the same parameters and start height: where a cell's list is the same in both
/// (the same entries, bit for bit, in the same order), a point in it computes the same bits.
/// So if no cell that a box overlaps lists differently in the two media, the child's droplet
/// takes exactly the parent's steps over that interval; by induction from the identical start,
/// over every interval before the first one whose box overlaps a changed cell. The droplet
/// resumes from the snapshot that begins that interval; if there is none (every box clean
/// up to the droplet's end), the parent's result is the child's. The batch kernel's
/// per-lane neighbour lists only choose which points run the exact resolve, so they do not
/// enter the rule (each lane computes the scalar kernel's bits). The box-to-cells map uses
/// GrainGrid::begin's own expressions, which are monotone in the coordinates, so the cells
/// of every position inside a box lie within the cells of its corners (resume_step).
#include <cstdint>
#include <memory>
#include <vector>

#include "core/droplet_result.hpp"
#include "core/grain_grid.hpp"

namespace droptort {

/// One droplet's recording.
struct DropletRecording {
    double x0 = 0.0;  ///< its start
    /// Snapshot j is the droplet after steps[j] = j * record_every steps: state (DropletBatch's
    /// saved lane), touched (its touched-grain flags), path_points (its compact path's length),
    /// and box (x0, x1, y0, y1: the positions before collisions over steps (steps[j-1],
    /// steps[j]]; empty for j = 0).
    std::vector<long> steps;
    std::vector<double> state;           ///< snapshots' states, saved_lane_size doubles each
    std::vector<std::uint8_t> touched;   ///< snapshots' touched flags, one byte per grain each
    std::vector<std::size_t> path_points;
    std::vector<double> box;             ///< 4 per snapshot
    std::vector<PathPoint> path;         ///< the compact path up to the last snapshot (or the end)
    /// When the droplet ended: its result and the box of its last steps after the last snapshot.
    std::shared_ptr<const DropletResult> result;
    double end_box[4] = {0.0, 0.0, 0.0, 0.0};
};

/// A medium's recorded droplets, and what a resumed droplet must share with it.
struct MediumRecording {
    GrainGrid grid;            ///< the medium's broadphase: the cells a child compares
    /// The parameters, options and geometry a resumed droplet must share with it, the
    /// compact path's interval among them (compared before resuming)
    std::vector<double> key;
    std::vector<DropletRecording> drops;  ///< in any order; one per start x0
};

/// Per cell, 1 where the two grids' lists differ (their geometry must be the same).
std::vector<std::uint8_t> changed_cells(const GrainGrid& parent, const GrainGrid& child);

/// Where a droplet of the child medium may resume (resume_step): a prefix-sum table of the
/// changed cells, so a box's question costs four lookups.
class ChangedCells {
public:
    ChangedCells(const GrainGrid& parent, const GrainGrid& child);
    bool any() const { return any_; }
    /// Whether a point whose position before its collisions lies in box (x0, x1, y0, y1) can
    /// have had a changed cell's list as its candidates.
    bool touches(const double* box) const;

private:
    long count(int cx0, int cx1, int cy0, int cy1) const;  // changed cells in the rectangle
    int column(double xw) const;                           // GrainGrid::begin's cx
    int row(double y) const;                               // ... its cy
    const GrainGrid& g_;
    std::vector<long> sum_;  // (nx + 1) x (ny + 1) prefix sums
    bool any_ = false;
};

/// -1: start afresh. Otherwise the snapshot the droplet resumes from, or the number of
/// snapshots when its recorded result stands (it ended and no box met a changed cell).
long resume_step(const DropletRecording& d, const ChangedCells& changed);

}  // namespace droptort
