#pragma once
// A generative encoding of a grain layout: a few parameters that place many grains coherently.
// A search over grain centres almost never builds the coherent structures that carry a droplet
// sideways (ramps, shelves, spirals around the periodic box), because it moves one coordinate
// of 90 at a time; over this encoding every optimizer (NLopt, pagmo, ...) moves whole chains.
//
// The given medium's grains (same count, same radii, in index order) are taken by C chains;
// the grains no chain takes keep their place in the given medium. Chain c has six parameters,
// in this order:
//   x, y    the centre of its first grain (x in [0, W), periodic when the medium is; y in [0, H])
//   angle   the direction from each grain to the next, in [-pi, pi) (periodic)
//   spacing centre distance of consecutive grains, as a multiple of the sum of their radii,
//           in [0, 1.5]: 1 touching, below 1 overlapping, 0 every grain of the chain in one place
//   bend    the change of direction from one grain to the next, in [-0.5, 0.5] radians
//           (0: a straight chain; otherwise an arc or a spiral)
//   weight  the chain's share of all grains, in [0, 1] (shares summing to more than 1 are
//           scaled to sum to 1); counts by largest remainder, ties to the earlier chain
// Positions leave the box as the search space does (x wraps when periodic, y reflects at 0 and
// H); with side walls x reflects at them too, so a chain that reaches a wall zigzags back. The
// start point has every weight 0, so it decodes to the given medium itself (every search's
// evaluation 1); its other parameters are drawn uniformly in their box from the search seed.
// The encoding knows nothing of any known layout.
//
// Kind "ramps" is the same idea narrowed to what can carry a falling droplet: R straight chains
// (ramps), five parameters each, in this order:
//   x, y    the centre of its first grain, as for chains
//   angle   its direction, in [-pi, 0] (periodic: downhill only, -pi/2 straight down, 0 and -pi
//           horizontal to the right and to the left)
//   spacing as for chains, in [0.5, 1.5]
//   weight  as for chains
// With grains of unequal radii a ramp lays their tops on its line, not their centres (each
// centre raised by the largest radius less its own), so that a small grain between large ones
// leaves no dip to trap a rolling droplet; with equal radii the two are the same.
// A ramp of touching or spaced grains covers more area than the given medium's overlapping
// grains, so its layouts would mostly break the porosity constraint. The decoder repairs that:
// while the layout covers more of the box than the porosity constraint allows (porosity below
// the start's minus the tolerance), it lays the last grain of the longest ramp onto that ramp's
// first grain, where it adds no area. Every decoded layout thus has a porosity at or just above
// the band's lower edge (by less than one grain's area) or above, and the optimizer searches
// ramps, not the constraint. The start point decodes to
// the given medium (every weight 0), as for chains.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "objectives/objective.hpp"

namespace droptort {

struct EncodingSettings {
    std::string kind = "none";  // "none" | "chains" | "ramps"
    int chains = 3;             // C: chains, or ramps
    void validate(int grains) const;  // throws InputError naming the field (under "encoding.")
};

nlohmann::json encoding_settings_to_json(const EncodingSettings& s);
// Strict: unknown keys and bad values are InputErrors naming their path.
EncodingSettings encoding_settings_from_json(const nlohmann::json& j, const std::string& path);

inline constexpr int kChainParameters = 6;
inline constexpr int kRampParameters = 5;

// Parameters per chain of an encoding kind ("chains" 6, "ramps" 5).
int encoding_parameters(const std::string& kind);

// The full layout (x0, y0, x1, y1, ...) of 'base''s grains that parameters p decode to.
std::vector<double> decode_chains(const Medium& base, int chains, std::span<const double> p);
// The same for ramps, repaired up to porosity 'porosity_floor' (see above); min_gap > 0: the
// grains of a ramp keep at least that surface gap and no grain is hidden.
std::vector<double> decode_ramps(const Medium& base, int ramps, std::span<const double> p, double porosity_floor,
                                 double min_gap = 0.0);
// A switchback for media with side walls: the given grains, in index order, laid as legs from wall
// to wall, each downhill toward the other wall and ending `gap` short of it; the next leg starts
// against that wall, below the end of the one above, and runs back. A droplet rolling off a leg's
// end falls through the opening onto the next leg and rolls the other way: ramps that alternate
// direction and hand the droplet down. Six parameters, in this order (switchback_box: the ranges
// random samples are drawn from):
//   y0       the first leg's start height, in [H/2, H]
//   slope    each leg's downhill angle, in [0, 0.3] radians
//   spacing  centre distance of consecutive grains over the sum of their radii, in [0.8, 1.4]
//   gap      the opening left at a leg's end, a fraction of the width, in [0.05, 0.45]
//   drop     the share of the height the legs leave free below them that goes between them (a
//            leg starts a grain's diameter plus drop x free / turns below the one above), in [0, 1]
//   side     below 0.5 the first leg starts at the left wall, else at the right, in [0, 1]
// Unequal radii: the legs' tops on their lines, as the ramps'. Where the legs turn does not
// depend on the drop, so the free height is measured by laying them once without it. Grains
// that still go below the bottom (the legs do not fit) are hidden under the first grain, and the
// ones after them too; the porosity is then repaired as the ramps' is
// (the fewest trailing visible grains hidden under the first, by bisection), unless min_gap > 0:
// then consecutive grains and legs keep at least that surface gap and nothing more is hidden.
inline constexpr int kSwitchbackParameters = 6;
// The ranges an encoding's random samples are drawn from, parameter by parameter.
template <int N>
struct ParameterBox {
    double lo[N], hi[N];
};
using SwitchbackBox = ParameterBox<kSwitchbackParameters>;
SwitchbackBox switchback_box(double height);
std::vector<double> decode_switchbacks(const Medium& base, std::span<const double> p, double porosity_floor,
                                       double min_gap = 0.0);

// Thick switchbacks for dense media with side walls: the given grains, in index order, in `legs`
// legs of equal grain counts from wall to wall, each leg as many packed rows as its grains need
// to span the width (grain i of a leg in row i mod rows of column i / rows; the rows sqrt(3)/2 of
// the spacing apart, every other one half a grain along), the next leg starting against the wall
// the last ran towards, `channel` below its bottom row. Where the porosity band keeps more grains
// visible than one-row legs can hold with channels wide enough for a droplet, the legs thicken
// instead of multiplying. Seven parameters, in this order (thick_switchback_box: the ranges
// random samples are drawn from):
//   y0       the first leg's top row, in [0.8 H, H]
//   slope    each leg's downhill angle, in [0, 0.15] radians
//   spacing  centre distance of a row's consecutive grains over their mean diameter, in [0.8, 1.2]
//   gap      the opening left at a leg's end, a fraction of the width, in [0.05, 0.3]
//   legs     the leg count, the floor of the parameter, in [2, 8)
//   side     below 0.5 the first leg starts at the left wall, else at the right, in [0, 1]
//   channel  the height between a leg's bottom row and the next leg's top row, in mean grain
//            diameters, in [0.5, 2.5]
// With unequal radii the top row's tops lie on its line, as a ramp's. Grains below the bottom
// (and the ones after them) are hidden under the first; the porosity is then repaired as the
// ramps' unless min_gap > 0 (then grains and legs keep that gap).
inline constexpr int kThickSwitchbackParameters = 7;
using ThickSwitchbackBox = ParameterBox<kThickSwitchbackParameters>;
ThickSwitchbackBox thick_switchback_box(double height);
std::vector<double> decode_thick_switchbacks(const Medium& base, std::span<const double> p, double porosity_floor,
                                             double min_gap = 0.0);

// A thick ramp for periodic media: the given grains, in index order, laid as one ramp of `layers`
// rows stacked below each other (grain k in row k mod layers, column k / layers; each row below
// the one above by the rows' hexagonal spacing and shifted half a grain along, so that they
// pack), wound around the periodic box from its start down towards the bottom, each winding
// `channel` above the next. Where the porosity band keeps more grains visible than one row can
// wind without channels too narrow for a droplet, thicker ramps wind fewer times with wider
// channels between them. Six parameters, in this order (thick_ramp_box: the ranges random
// samples are drawn from):
//   x0, y0   the centre of the top row's first grain, x0 in [0, W), y0 in [H/2, H]
//   side     below 0.5 the ramp runs to the right (x increasing), else to the left, in [0, 1]
//   spacing  centre distance of consecutive grains of a row over their mean diameter, in
//            [0.8, 1.3]; the rows are sqrt(3)/2 of that apart
//   layers   the row count, the floor of the parameter, in [1, 6)
//   channel  the gap between a winding's bottom row and the next winding's top row, in mean
//            grain diameters, in [0.5, 4] (the ramp's slope follows: one winding per width)
// With unequal radii the top row's tops lie on its line, as a ramp's. Grains that go below the
// bottom are hidden under the first (the ramp ends there); the porosity is then repaired as the
// ramps' (the fewest trailing visible grains hidden under the first).
// With min_gap > 0 the grains keep at least that surface gap in and across rows and windings,
// and nothing more is hidden.
inline constexpr int kThickRampParameters = 6;
using ThickRampBox = ParameterBox<kThickRampParameters>;
ThickRampBox thick_ramp_box(double width, double height);
std::vector<double> decode_thick_ramp(const Medium& base, std::span<const double> p, double porosity_floor,
                                      double min_gap = 0.0);
// How wide the channels between the windings of one touching row of the grains the porosity
// floor leaves visible would be, wound around the periodic box (or zigzagged from wall to wall)
// from top to bottom, once at least, over the grains' mean diameter. The ramp search samples
// thick ramps (thick switchbacks between walls) where it is below 1.25.
double one_row_channel(const Medium& base, double porosity_floor);

// The repair's floor for an objective over base's full layout: the lowest porosity its
// constraint accepts (the start's minus the tolerance; read off constraint() at the start).
double ramp_porosity_floor(const Objective& objective, const Medium& base);

// An objective over the encoding's parameters: evaluates the decoded layout with 'inner'
// (whose space must be the full layout of 'base').
class EncodedObjective final : public Objective {
public:
    EncodedObjective(const Objective& inner, const Medium& base, EncodingSettings s, std::uint64_t seed);

    Evaluation evaluate(std::span<const double> p) const override { return inner_.evaluate(decode(p)); }
    const SearchSpace& space() const override { return space_; }
    std::string name() const override { return inner_.name(); }
    nlohmann::json settings() const override;
    double constraint(std::span<const double> p) const override { return inner_.constraint(decode(p)); }
    double min_gap() const override { return inner_.min_gap(); }
    std::vector<std::vector<PathPoint>> probe_paths(std::span<const double> p, int every) const override {
        return inner_.probe_paths(decode(p), every);
    }

    std::vector<double> decode(std::span<const double> p) const;

private:
    const Objective& inner_;
    Medium base_;
    EncodingSettings s_;
    SearchSpace space_;
    double porosity_floor_ = 0.0;
};

}  // namespace droptort
