// The measured x-momentum balance of a wall-bounded run (docs/walls.md, docs/ANALYSIS.md §5c)
// against the stresses its walls took. In a steady state, with f the drag per volume on the
// suspension (SPEC §8: f = (9 eta phi / (2 a^2 l_d)) (U - u_x)),
//
//   sigma_xy(y) = tau_bottom - G(y),   G(y) = int_0^y f dy'     (the suspension below y)
//   tau_bottom + tau_top = G(Ly) = D / A                        (the whole suspension)
//
// tau_* the shear force per area on each wall, D the total drag. From the profiles alone
// (sigma_xy of the gap's interior bins, phi and u_x of every bin), the line through the
// interior gives tau_bottom = mean(sigma_xy + G) and tau_top = G(Ly) - tau_bottom; these meet
// the run's recorded wall stresses and drag (the profile's /walls, WallRecord) within errors
// when the coarse-graining, the drag and the wall bookkeeping are right. The interior only:
// the bins within one large diameter of a wall plane lack the wall particles' share of the
// wall pairs' stress. The y balance, a uniform sigma_yy equal to the walls' normal stresses,
// is reported beside it.
//
// Errors: a bin's G error sums the drag errors of the bins below it as fully correlated (an
// upper bound: the velocity of the whole suspension fluctuates together); tau_bottom's error
// is the larger of the interior bins' mean error and the scatter of their estimates; the
// profile and the wall values are compared as independent, z = difference / combined error.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "profiles/profiles.hpp"

namespace densus::analysis {

struct ValueError {
  double value = std::numeric_limits<double>::quiet_NaN(), error = value;
};

struct WallBalance {
  std::string flow;
  double y_bottom = std::numeric_limits<double>::quiet_NaN(), y_top = y_bottom;  // wall planes
  double drag_length = std::numeric_limits<double>::quiet_NaN(), max_z = 3;
  std::size_t n_interior = 0;
  // per bin: centre, wall_region, imposed U, measured u_x, phi (by centre), sigma_xy and its
  // error, the drag per volume f and its error, G at the bin centre, and the walls' line
  // tau_bottom(walls) - G
  std::vector<double> y, U, ux, phi, sigma_xy, sigma_xy_err, drag, drag_err, G, walls_line;
  std::vector<int> region;
  // x balance: from the profiles, from the walls' observables, their difference in errors
  ValueError tau_bottom_profile, tau_top_profile, drag_profile;
  ValueError tau_bottom_walls, tau_top_walls, drag_walls;
  double z_bottom = std::numeric_limits<double>::quiet_NaN(), z_top = z_bottom, z_drag = z_bottom;
  double z_steady = z_bottom;  // the walls' own: tau_bottom + tau_top against the drag
  // y balance: the interior's sigma_yy against the normal stresses on the walls
  // (wall_stress_bottom[1] = sigma_yy, wall_stress_top[1] = -sigma_yy)
  ValueError sigma_yy_profile, normal_bottom_walls, normal_top_walls;
  double z_normal_bottom = z_bottom, z_normal_top = z_bottom;
  bool closes = false;  // |z_bottom|, |z_top|, |z_drag| all <= max_z
};

// Throws InputError naming the file (`source`) when the profile has no walls, no wall
// stresses, no l_d, fewer than 2 interior bins, or max_z <= 0.
WallBalance check_wall_balance(const ProfileResult& r, const std::string& source, double max_z = 3);

// One line (the verdict and the three z) and the table of the numbers, several lines.
std::string wall_balance_line(const WallBalance& b);
std::string wall_balance_text(const WallBalance& b);

}  // namespace densus::analysis
