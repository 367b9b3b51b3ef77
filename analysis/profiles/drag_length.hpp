// The length l_d of the momentum balance (SPEC §8, docs/ANALYSIS.md §5), in units of a: the
// engine's drag on the particles of a slab, sum_i 6 pi eta a_i (U - u_i), per slab volume,
// written as (9 eta phi / (2 a^2 l_d)) (U - u) with phi the solid volume fraction of the same
// particles:
//
//   l_d = 3 sum_i v_i / (4 pi a^2 sum_s a_s)
//
// where v_i are the solid volumes phi counts (spheres; the union volume of a rod) and a_s the
// radii of the spheres that carry drag (free spheres and every member sphere of a rod: the
// engine's drag acts on each member with its own radius and velocity). Spheres give
// <a^3>/(a^2 <a>) (1.56 for equal numbers of radii a and 1.4a); a single sphere of radius a
// gives 1, the paper's Eq. 22.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace densus::analysis {

// l_d from the total solid volume and the summed radii of the drag-carrying spheres, in units
// of `a` (the length unit, /parameters@radius_small).
double drag_length(double total_volume, double sum_radii, double a);

// Spheres of the given radii (each carries its own volume): <a^3>/(a^2 <a>).
double drag_length_spheres(const std::vector<double>& radii, double a);

// Union volume of n_s equal spheres of radius r on a line, centre spacing s (SPEC §3.4): the
// member volumes less the lenses of neighbouring members (exact when no three overlap,
// s >= r, as for every rod of the paper).
double rod_union_volume(std::size_t n_s, double r, double s);

// A rod of n_s members of radius r at spacing s: 3 V_union / (4 pi a^2 n_s r).
double drag_length_rod(std::size_t n_s, double r, double s, double a);

// The l_d of a set of inhomogeneous runs (the runs behind a collapse): their common value.
// Runs that do not record it are skipped (and counted in `source`); runs that differ beyond
// rounding (1e-6 relative) are named in `warning` and their mean is kept. NaN when no run
// records it.
struct DragLengthChoice {
  double value = std::nan("");
  std::string source, warning;
};
DragLengthChoice common_drag_length(const std::vector<std::string>& runs,
                                    const std::vector<double>& values);

}  // namespace densus::analysis
