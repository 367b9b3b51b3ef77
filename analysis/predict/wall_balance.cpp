#include "predict/wall_balance.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace densus::analysis {

namespace {

double z_of(double a, double ea, double b, double eb) {
  const double e = std::hypot(ea, eb);
  return e > 0 ? (a - b) / e : std::nan("");
}

// The mean of v over the interior bins and its error: the larger of the bins' mean error
// (fully correlated bins) and the standard error of their scatter.
ValueError interior_mean(const std::vector<double>& v, const std::vector<double>& e,
                         const std::vector<int>& region) {
  double s = 0, se = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (region[k] == 0 && std::isfinite(v[k])) {
      s += v[k];
      se += std::isfinite(e[k]) ? e[k] : 0.0;
      ++n;
    }
  ValueError m;
  if (n < 2) return m;
  m.value = s / static_cast<double>(n);
  double ss = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (region[k] == 0 && std::isfinite(v[k])) ss += (v[k] - m.value) * (v[k] - m.value);
  const double scatter = std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
  m.error = std::max(se / static_cast<double>(n), scatter);
  return m;
}

void check_input(const ProfileResult& r, const std::string& source, double max_z) {
  require(max_z > 0, "--max-z", max_z, "> 0 (the largest |z| that counts as closed)");
  if (!r.walls.on)
    throw InputError("balance: " + source + " is not a profile of a wall-bounded run (no /walls)");
  if (r.walls.n_samples == 0)
    throw InputError("balance: " + source +
                     " records no wall stresses over its window (the run file has no "
                     "wall_stress_bottom/top and drag_force samples there)");
  if (!std::isfinite(r.drag_length) || !(r.drag_length > 0))
    throw InputError("balance: " + source + " has no /@drag_length (l_d): rerun `profiles`");
  if (r.wall_region.size() != r.y.size())
    throw InputError("balance: " + source + " has no /profiles/wall_region for its bins");
}

// Per bin: U, the drag per volume f and its error, G at the bin centre and its error (upper
// bound: the drag errors below summed).
void drag_profile(const ProfileResult& r, WallBalance& b, std::vector<double>& G_err) {
  const std::size_t nb = r.y.size();
  const double w = r.geometry.width(), c = 9 * r.eta / (2 * r.a * r.a * b.drag_length);
  double cum = 0, cum_err = 0;
  G_err.assign(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    b.U.push_back(wall_flow_ux(r.walls, r.y[k]));
    const double slip = b.U[k] - r.ux.value[k], phi = r.phi.value[k];
    // an empty bin (no particle in any frame: a wall layer) carries no drag
    const bool empty = !std::isfinite(slip) || !(phi > 0);
    b.drag.push_back(empty ? 0.0 : c * phi * slip);
    b.drag_err.push_back(empty ? 0.0 : c * std::hypot(slip * r.phi.error[k], phi * r.ux.error[k]));
    b.G.push_back(w * (cum + b.drag[k] / 2));
    G_err[k] = w * (cum_err + b.drag_err[k] / 2);
    cum += b.drag[k];
    cum_err += b.drag_err[k];
  }
  b.drag_profile = {w * cum, w * cum_err};
}

}  // namespace

WallBalance check_wall_balance(const ProfileResult& r, const std::string& source, double max_z) {
  check_input(r, source, max_z);
  const auto& wr = r.walls;
  const std::size_t nb = r.y.size();
  WallBalance b;
  b.flow = wr.flow;
  b.y_bottom = wr.y_bottom;
  b.y_top = wr.y_top;
  b.max_z = max_z;
  b.drag_length = r.drag_length;
  b.y = r.y;
  b.ux = r.ux.value;
  b.phi = r.phi.value;
  b.region = r.wall_region;
  std::vector<double> G_err, syy(nb), syy_err(nb);
  drag_profile(r, b, G_err);
  // the bottom wall's stress as each interior bin gives it: sigma_xy + G
  std::vector<double> at_bottom(nb), at_bottom_err(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    b.sigma_xy.push_back(r.sigma[9 * k + 1]);
    b.sigma_xy_err.push_back(r.sigma_err[9 * k + 1]);
    syy[k] = r.sigma[9 * k + 4];
    syy_err[k] = r.sigma_err[9 * k + 4];
    at_bottom[k] = b.sigma_xy[k] + b.G[k];
    at_bottom_err[k] = std::hypot(b.sigma_xy_err[k], G_err[k]);
    if (b.region[k] == 0) ++b.n_interior;
  }
  if (b.n_interior < 2)
    throw InputError("balance: " + source + " has " + std::to_string(b.n_interior) +
                     " bins in the gap's interior (wall_region 0); needs >= 2: use narrower "
                     "bins or a wider gap");
  b.tau_bottom_profile = interior_mean(at_bottom, at_bottom_err, b.region);
  b.tau_top_profile = {b.drag_profile.value - b.tau_bottom_profile.value,
                       std::hypot(b.drag_profile.error, b.tau_bottom_profile.error)};
  b.tau_bottom_walls = {wr.bottom.value[0], wr.bottom.error[0]};
  b.tau_top_walls = {wr.top.value[0], wr.top.error[0]};
  b.drag_walls = {wr.drag.value[0], wr.drag.error[0]};
  for (std::size_t k = 0; k < nb; ++k) b.walls_line.push_back(b.tau_bottom_walls.value - b.G[k]);
  auto z = [](const ValueError& p, const ValueError& m) {
    return z_of(p.value, p.error, m.value, m.error);
  };
  b.z_bottom = z(b.tau_bottom_profile, b.tau_bottom_walls);
  b.z_top = z(b.tau_top_profile, b.tau_top_walls);
  b.z_drag = z(b.drag_profile, b.drag_walls);
  b.z_steady = z_of(b.tau_bottom_walls.value + b.tau_top_walls.value,
                    std::hypot(b.tau_bottom_walls.error, b.tau_top_walls.error), b.drag_walls.value,
                    b.drag_walls.error);
  b.sigma_yy_profile = interior_mean(syy, syy_err, b.region);
  b.normal_bottom_walls = {wr.bottom.value[1], wr.bottom.error[1]};
  b.normal_top_walls = {wr.top.value[1], wr.top.error[1]};
  b.z_normal_bottom = z(b.sigma_yy_profile, b.normal_bottom_walls);
  b.z_normal_top = z_of(b.sigma_yy_profile.value, b.sigma_yy_profile.error,
                        -b.normal_top_walls.value, b.normal_top_walls.error);
  b.closes = std::abs(b.z_bottom) <= max_z && std::abs(b.z_top) <= max_z &&
             std::abs(b.z_drag) <= max_z;  // false where a z is NaN
  return b;
}

std::string wall_balance_line(const WallBalance& b) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s against the walls (|z| <= %g): z %+.2f bottom wall, %+.2f top wall, %+.2f "
                "drag (profiles - walls' observables)",
                b.closes ? "closes" : "does NOT close", b.max_z, b.z_bottom, b.z_top, b.z_drag);
  return buf;
}

std::string wall_balance_text(const WallBalance& b) {
  std::string s;
  char buf[320];
  auto row = [&](const char* what, const ValueError& p, const ValueError& m, double z) {
    std::snprintf(buf, sizeof buf, "  %-34s %10.4g +- %-9.2g  %10.4g +- %-9.2g %+6.2f\n", what,
                  p.value, p.error, m.value, m.error, z);
    s += buf;
  };
  std::snprintf(buf, sizeof buf, "  x momentum (%zu interior bins, l_d %.4g):\n", b.n_interior,
                b.drag_length);
  s += buf;
  std::snprintf(buf, sizeof buf, "  %-34s %23s %23s %6s\n", "", "profiles", "walls (observables)",
                "z");
  s += buf;
  row("shear stress on the bottom wall", b.tau_bottom_profile, b.tau_bottom_walls, b.z_bottom);
  row("shear stress on the top wall", b.tau_top_profile, b.tau_top_walls, b.z_top);
  row("drag per wall area", b.drag_profile, b.drag_walls, b.z_drag);
  std::snprintf(buf, sizeof buf,
                "  the walls' own balance: tau_bottom + tau_top = %.4g, drag per area %.4g (z "
                "%+.2f; steady state: small)\n",
                b.tau_bottom_walls.value + b.tau_top_walls.value, b.drag_walls.value, b.z_steady);
  s += buf;
  std::snprintf(buf, sizeof buf,
                "  y momentum: interior sigma_yy %.4g +- %.2g; walls' normal stresses: bottom "
                "%.4g +- %.2g (z %+.2f), -top %.4g +- %.2g (z %+.2f)\n",
                b.sigma_yy_profile.value, b.sigma_yy_profile.error, b.normal_bottom_walls.value,
                b.normal_bottom_walls.error, b.z_normal_bottom, -b.normal_top_walls.value,
                b.normal_top_walls.error, b.z_normal_top);
  s += buf;
  return s;
}

}  // namespace densus::analysis
