#pragma once
// Path-guided local search: the paper's accept-if-better loop, whose moves use what the
// simulation tells. Most grains of a layout are never touched, so most coordinates have no
// effect on T; this search relocates them to where the droplets' recorded centre-of-mass paths
// pass, just under the path and ahead of the motion, so that a falling droplet is caught and
// deflected sideways and a rolling one finds a floor that carries it on. Mixed with the
// paper's moves (all grains jittered, one touched grain moved), K candidates per iteration in
// parallel, the best improving one accepted.
#include <vector>

#include "core/droplet_result.hpp"
#include "core/settings_table.hpp"
#include "search/optimizer.hpp"
#include "search/registry.hpp"

namespace droptort {

struct PathGuidedSettings {
    int batch = 8;               // K candidates per iteration
    double relocate = 0.6;       // probability of a path-guided relocation per candidate
    int moves = 1;               // grains relocated per relocation move: 1 ... moves (uniform)
    double touched = 0.2;        // probability of moving one touched grain (else: jitter all)
    double step = 0.005;         // jitter of every coordinate: uniform in +-step x its box width
    double touched_step = 0.03;  // touched-grain move
    double droplet_radius = 0.045;  // distance from the path to a relocated grain's surface
    double ahead = 0.5;          // how far ahead of the motion, in grain radii (uniform 0 ... ahead)
    int path_every = 20;         // probe: a path point every this many steps
};

// The moves' settings (every one but batch), which the optimizers that make these moves
// (map-elites, and the polish of beam and ramp-search) take into their own tables.
const SettingsTable<PathGuidedSettings>& path_guided_moves_table();
// path-guided's own: batch and the moves.
const SettingsTable<PathGuidedSettings>& path_guided_table();
OptimizerSpec path_guided_spec();

class PathGuidedSearch final : public Optimizer {
public:
    explicit PathGuidedSearch(PathGuidedSettings s) : s_(s) {}
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    void run_from(Evaluator& evaluator, std::uint64_t seed, const std::vector<double>& layout,
                  const Evaluation& e) override;
    std::string name() const override { return "path-guided"; }
    nlohmann::json settings() const override { return path_guided_table().to_json(s_); }

private:
    PathGuidedSettings s_;
};

// The grains of a search space: each grain's x and y coordinates and radius (none in an
// encoded space), and the medium's height.
struct GrainCoords {
    int grain;
    std::size_t cx, cy;
    double r;
};
std::vector<GrainCoords> grain_coords(const SearchSpace& space, double& height);

class RandomStream;
// One candidate made from 'x' in place: with probability s.relocate a path-guided relocation of
// 1 ... s.moves untouched grains (touched ones if none is untouched), with s.touched one
// touched grain moved by +-touched_step, else every coordinate jittered. Draws from rng only.
void path_guided_variation(std::vector<double>& x, const SearchSpace& space, const std::vector<GrainCoords>& grains,
                           double height, const std::vector<std::vector<PathPoint>>& paths,
                           const std::vector<int>& touched_grains, const PathGuidedSettings& s, RandomStream& rng);

// The search itself from layout x (evaluated as e) until the evaluator stops: K candidates per
// iteration, the best improving one accepted, the paths probed again after each acceptance.
// Iteration it's candidate k draws from stream (seed, stream0 + it * K + k).
void path_guided_descent(Evaluator& ev, std::uint64_t seed, std::uint64_t stream0, std::vector<double> x, Evaluation e,
                         const PathGuidedSettings& s);

// One path-guided relocation of grain g (coordinates cx, cy of 'x'): its centre goes just under
// a point of the paths, ahead of the motion there. u1 .. u4 are uniform in [0, 1): which point,
// which side (when the motion is vertical), how far ahead. The layout's other coordinates are
// not touched. Returns false when the paths hold no point inside the medium.
bool relocate_under_path(std::vector<double>& x, std::size_t cx, std::size_t cy, double radius,
                         const std::vector<std::vector<PathPoint>>& paths, double height,
                         const PathGuidedSettings& s, double u1, double u2, double u3, double u4);

}  // namespace droptort
