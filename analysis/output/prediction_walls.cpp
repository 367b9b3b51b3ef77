#include "output/prediction_walls.hpp"

#include <cmath>
#include <sstream>

#include "core/text_io.hpp"

namespace densus::analysis {

namespace {
std::vector<double> dataset(const h5::Group& g, const char* n) {
  return g.open_dataset(n).read_all<double>();
}
}  // namespace

void write_walls_h5(const h5::Group& root, const PredictionOutput& p) {
  const auto& w = p.walls;
  if (!w.on) return;
  const auto& r = p.result;
  const auto g = root.create_group("walls");
  g.set_attr("flow", w.flow);
  g.set_attr("source", w.source);
  g.set_attr("y_bottom", w.y_bottom);
  g.set_attr("y_top", w.y_top);
  g.set_attr("no_slip_offset", w.no_slip_offset);
  g.set_attr("slip_length", w.slip_length);
  g.set_attr("v_bottom", w.v_bottom);
  g.set_attr("v_top", w.v_top);
  g.set_attr("u_max", w.u_max);
  g.set_attr("near_wall_width", w.near_wall_width);
  g.set_attr("wall_stress_bottom", r.wall_stress_bottom);
  g.set_attr("wall_stress_top", r.wall_stress_top);
  g.set_attr("drag_per_area", r.drag_per_area);
  const hsize_t n = r.u.size();
  g.write("u", r.u.data(), {n});
  const auto& b = p.bands;
  if (b.n_ok >= 2 && b.u_lo.size() == n) {
    g.write("u_lo", b.u_lo.data(), {n});
    g.write("u_hi", b.u_hi.data(), {n});
    g.set_attr("wall_stress_bottom_lo", b.tau_bottom_lo);
    g.set_attr("wall_stress_bottom_hi", b.tau_bottom_hi);
    g.set_attr("wall_stress_top_lo", b.tau_top_lo);
    g.set_attr("wall_stress_top_hi", b.tau_top_hi);
  }
  if (!p.has_measured) return;
  g.set_attr("n_core", static_cast<std::int64_t>(w.n_core));
  g.set_attr("rms_rel_phi_core", w.rms_phi);
  g.set_attr("rms_abs_phi_core", w.rms_abs_phi);
  g.set_attr("rms_rel_J_core", w.rms_J);
  g.set_attr("rms_rel_mu_core", w.rms_mu);
  g.set_attr("rms_rel_Theta_s_core", w.rms_theta);
  g.set_attr("rms_abs_u_core", w.rms_abs_u);
  g.set_attr("rms_abs_u", w.rms_abs_u_all);
  g.set_attr("measured_wall_stress_bottom", w.measured_tau_bottom);
  g.set_attr("measured_wall_stress_top", w.measured_tau_top);
  g.set_attr("measured_t_start", w.t_start);
  g.set_attr("measured_t_end", w.t_end);
  g.write("near_wall", w.near_wall.data(), {n});
  g.write("measured_u", w.m_u.data(), {n});
  g.write("measured_u_err", w.m_u_err.data(), {n});
}

void read_walls_h5(const h5::Group& root, PredictionOutput& p) {
  if (!root.exists("walls")) return;
  auto& w = p.walls;
  auto& r = p.result;
  const auto g = root.open_group("walls");
  w.on = true;
  w.flow = g.attr_string("flow");
  w.source = g.attr_string("source");
  w.y_bottom = g.attr_double("y_bottom");
  w.y_top = g.attr_double("y_top");
  w.no_slip_offset = g.attr_double("no_slip_offset");
  if (g.has_attr("slip_length")) w.slip_length = g.attr_double("slip_length");
  w.v_bottom = g.attr_double("v_bottom");
  w.v_top = g.attr_double("v_top");
  w.u_max = g.attr_double("u_max");
  w.near_wall_width = g.attr_double("near_wall_width");
  r.wall_stress_bottom = g.attr_double("wall_stress_bottom");
  r.wall_stress_top = g.attr_double("wall_stress_top");
  r.drag_per_area = g.attr_double("drag_per_area");
  r.u = dataset(g, "u");
  auto& b = p.bands;
  if (g.exists("u_lo")) {
    b.u_lo = dataset(g, "u_lo");
    b.u_hi = dataset(g, "u_hi");
    b.tau_bottom_lo = g.attr_double("wall_stress_bottom_lo");
    b.tau_bottom_hi = g.attr_double("wall_stress_bottom_hi");
    b.tau_top_lo = g.attr_double("wall_stress_top_lo");
    b.tau_top_hi = g.attr_double("wall_stress_top_hi");
  }
  if (!g.has_attr("n_core")) return;
  w.n_core = static_cast<std::size_t>(g.attr_int("n_core"));
  w.rms_phi = g.attr_double("rms_rel_phi_core");
  w.rms_abs_phi = g.attr_double("rms_abs_phi_core");
  w.rms_J = g.attr_double("rms_rel_J_core");
  w.rms_mu = g.attr_double("rms_rel_mu_core");
  w.rms_theta = g.attr_double("rms_rel_Theta_s_core");
  w.rms_abs_u = g.attr_double("rms_abs_u_core");
  w.rms_abs_u_all = g.attr_double("rms_abs_u");
  w.measured_tau_bottom = g.attr_double("measured_wall_stress_bottom");
  w.measured_tau_top = g.attr_double("measured_wall_stress_top");
  w.t_start = g.attr_double("measured_t_start");
  w.t_end = g.attr_double("measured_t_end");
  w.near_wall = dataset(g, "near_wall");
  w.m_u = dataset(g, "measured_u");
  w.m_u_err = dataset(g, "measured_u_err");
}

std::string walls_text(const PredictionOutput& p) {
  const auto& w = p.walls;
  if (!w.on) return "";
  const auto& r = p.result;
  const auto& b = p.bands;
  std::ostringstream s;
  s << "  walls (" << w.source << "): planes y = " << format_number(w.y_bottom) << ", "
    << format_number(w.y_top) << ", velocities " << format_number(w.v_bottom) << ", "
    << format_number(w.v_top) << "; "
    << (w.slip_length > 0 ? "Navier slip length " + format_number(w.slip_length) + " at "
                          : std::string("no slip at "))
    << format_number(w.no_slip_offset) << " into the gap\n"
    << "  wall shear stresses (force/area on the wall along x): bottom "
    << format_number(r.wall_stress_bottom) << ", top " << format_number(r.wall_stress_top);
  if (std::isfinite(b.tau_bottom_lo))
    s << " (68 % bands [" << format_number(b.tau_bottom_lo) << ", "
      << format_number(b.tau_bottom_hi) << "], [" << format_number(b.tau_top_lo) << ", "
      << format_number(b.tau_top_hi) << "])";
  s << "; drag per wall area " << format_number(r.drag_per_area) << "\n";
  if (std::isfinite(w.measured_tau_bottom) || std::isfinite(w.measured_tau_top))
    s << "  measured wall shear stresses ("
      << (w.run_files.size() > 1 ? "the mean of the " + std::to_string(w.run_files.size()) +
                                       " runs' wall_stress_*, each over its own window, t in ["
                                 : std::string("the run's wall_stress_*, mean over t in ["))
      << format_number(w.t_start) << ", " << format_number(w.t_end) << "]): bottom "
      << format_number(w.measured_tau_bottom) << ", top " << format_number(w.measured_tau_top)
      << "\n";
  if (p.has_measured)
    s << "  away from the walls (" << w.n_core << " of " << r.y.size() << " bins farther than "
      << format_number(w.near_wall_width) << " from a wall plane): RMS absolute error phi "
      << format_number(w.rms_abs_phi) << "; RMS relative error J " << format_number(w.rms_J)
      << ", mu " << format_number(w.rms_mu) << ", Theta_s " << format_number(w.rms_theta)
      << "; RMS error of u " << format_number(w.rms_abs_u) << " (all bins "
      << format_number(w.rms_abs_u_all) << ")\n";
  return s.str();
}

void add_wall_columns(const PredictionOutput& p, std::vector<std::string>& names,
                      std::vector<std::vector<double>>& cols) {
  const auto& w = p.walls;
  if (!w.on) return;
  names.push_back("u");
  cols.push_back(p.result.u);
  if (p.bands.u_lo.size() == p.result.u.size() && p.bands.n_ok >= 2) {
    names.push_back("u_lo");
    cols.push_back(p.bands.u_lo);
    names.push_back("u_hi");
    cols.push_back(p.bands.u_hi);
  }
  if (w.near_wall.size() == p.result.u.size()) {
    names.push_back("near_wall");
    cols.push_back(w.near_wall);
  }
}

}  // namespace densus::analysis
