#pragma once
/// \file
/// Physical and numerical parameters of one droplet simulation (docs/model.md\#default-parameters, \#stuck-and-failed).
/// Defaults are the paper's appendix set; SimParams{} is the documented default.
#include <string>

namespace droptort {

/// The most time steps one droplet may take (max_time / dt): 100 times the default run.
inline constexpr double kMaxSteps = 1e7;

/// The parameters of one droplet simulation (droptort.params/1), with the paper's defaults.
struct SimParams {
    int np = 20;                  ///< points on the ring
    double point_mass = 0.05;     ///< droplet mass 1 (mass 1 per point lets gravity crush the ring)
    double R0 = 0.03;             ///< initial radius; pressure inflates it to the stretch limit
    double ks = 19755.0;          ///< spring constant (Eq. 2)
    double kd = 365.0;            ///< spring damping (Eq. 2)
    double gravity_x = 0.0;       ///< gravity (appendix: (0, -3.4e4))
    double gravity_y = -3.4e4;
    double nRT = 2000.0;          ///< ideal-gas constant (Eq. 3)
    double dt = 2e-5;             ///< time step
    double max_stretch = 0.5;     ///< Provot limit: springs at most (1 + max_stretch) d0
    int constraint_passes = 5;    ///< Gauss-Seidel passes of the Provot constraint
    double k_pen = 197550.0;      ///< collision penalty stiffness, 10 ks by default
    double area_clamp = 0.01;     ///< pressure uses max(V, area_clamp * pi R0^2)
    int path_sample_interval = 1; ///< centre-of-mass path sampled every this many steps
    double max_time = 2.0;        ///< hard cap on simulated time
    double stuck_window = 0.05;   ///< stuck: y_com not 'stuck_drop' below its lowest within this time
    double stuck_drop = 0.01;
    double blowup_area = 100.0;   ///< failed: enclosed area above blowup_area * pi R0^2

    /// Throws InputError naming the first bad field and its allowed range.
    void validate() const;
};

}  // namespace droptort
