#include "output/prediction_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"
#include "output/fit_results.hpp"
#include "output/prediction_walls.hpp"

namespace densus::analysis {

namespace {

// Attributes of the run and /prediction: the solved profiles.
void write_solution(const h5::Group& root, const PredictionOutput& p) {
  root.set_attr("densus_analysis", "prediction");
  root.set_attr("format_version", std::int64_t{1});
  root.set_attr("closure", p.closure);
  root.set_attr("relations", p.relations_source);
  root.set_attr("weights", p.weights);
  root.set_attr("flow", p.flow);
  root.set_attr("phi_bar", p.phi_bar);
  root.set_attr("kappa", p.kappa);
  const auto& r = p.result;
  root.set_attr("P", r.P);
  root.set_attr("c", r.c);
  root.set_attr("residual", r.residual);
  root.set_attr("net_drag", r.net_drag);
  root.set_attr("iterations", static_cast<std::int64_t>(r.iterations));
  root.set_attr("restarts", static_cast<std::int64_t>(r.restarts));
  const auto g = root.create_group("prediction");
  const hsize_t n = r.y.size();
  g.write("y", r.y.data(), {n});
  g.write("U", r.U.data(), {n});
  g.write("phi", r.phi.data(), {n});
  g.write("J", r.J.data(), {n});
  g.write("mu", r.mu.data(), {n});
  g.write("Theta_s", r.theta.data(), {n});
  g.write("sign", r.sign.data(), {n});
  root.set_attr("start", p.start);
  root.set_attr("drag_length", p.drag_length);
  root.set_attr("drag_length_source", p.drag_length_source);
  root.set_attr("closure_rms_lnJ", p.closure_rms_lnJ);
  root.set_attr("closure_n", static_cast<std::int64_t>(p.closure_n));
  root.set_attr("root_rule", p.root_rule);
  std::string notes;
  for (const auto& l : p.notes) notes += (notes.empty() ? "" : "\n") + l;
  if (!notes.empty()) root.set_attr("notes", notes);
}

// 68 % bands, /bands/<quantity>_{lo,hi}, where they have two draws or more
void write_bands(const h5::Group& root, const PredictBands& b, hsize_t n) {
  if (!(b.n_ok >= 2 && b.phi_lo.size() == n)) return;
  const auto bg = root.create_group("bands");
  bg.set_attr("n_requested", static_cast<std::int64_t>(b.n_requested));
  bg.set_attr("n_ok", static_cast<std::int64_t>(b.n_ok));
  bg.set_attr("method", b.method);
  bg.set_attr("P_lo", b.P_lo);
  bg.set_attr("P_hi", b.P_hi);
  bg.set_attr("note", b.note);
  bg.write("phi_lo", b.phi_lo.data(), {n});
  bg.write("phi_hi", b.phi_hi.data(), {n});
  bg.write("J_lo", b.J_lo.data(), {n});
  bg.write("J_hi", b.J_hi.data(), {n});
  bg.write("mu_lo", b.mu_lo.data(), {n});
  bg.write("mu_hi", b.mu_hi.data(), {n});
  bg.write("Theta_s_lo", b.theta_lo.data(), {n});
  bg.write("Theta_s_hi", b.theta_hi.data(), {n});
}

// closure/data per phi interval, one row per interval
void write_closure_check(const h5::Group& root, const std::vector<IntervalCheck>& check) {
  if (check.empty()) return;
  const auto cg = root.create_group("closure_check");
  const hsize_t m = check.size();
  std::vector<double> cols[10];
  for (const auto& i : check) {
    const double row[10] = {i.phi_lo, i.phi_hi, static_cast<double>(i.n), i.J, i.mu, i.theta, i.rJ,
                            i.rmu,    i.rtheta, i.flowing ? 1.0 : 0.0};
    for (int k = 0; k < 10; ++k) cols[k].push_back(row[k]);
  }
  const char* names[10] = {"phi_lo",       "phi_hi",  "n",        "J_data",        "mu_data",
                           "Theta_s_data", "J_ratio", "mu_ratio", "Theta_s_ratio", "flowing"};
  for (int k = 0; k < 10; ++k) cg.write(names[k], cols[k].data(), {m});
}

// /measured: the profile compared with and the RMS errors against it
void write_measured(const h5::Group& root, const PredictionOutput& p) {
  const auto m = root.create_group("measured");
  m.set_attr("source", p.measured_source);
  m.set_attr("P", p.measured_P);
  m.set_attr("rms_rel_phi", p.rms_phi);
  m.set_attr("rms_rel_J", p.rms_J);
  m.set_attr("rms_rel_mu", p.rms_mu);
  m.set_attr("rms_rel_Theta_s", p.rms_theta);
  m.set_attr("rms_abs_phi", p.rms_abs_phi);
  const hsize_t k = p.m_y.size();
  m.write("y", p.m_y.data(), {k});
  m.write("phi", p.m_phi.data(), {k});
  m.write("J", p.m_J.data(), {k});
  m.write("mu", p.m_mu.data(), {k});
  m.write("Theta_s", p.m_theta.data(), {k});
  m.write("phi_err", p.m_phi_err.data(), {k});
  m.write("J_err", p.m_J_err.data(), {k});
  m.write("mu_err", p.m_mu_err.data(), {k});
  m.write("Theta_s_err", p.m_theta_err.data(), {k});
}

}  // namespace

void write_prediction_h5(const std::string& filename, const PredictionOutput& p) {
  h5::File f(filename, h5::File::Mode::create);
  const auto root = f.root();
  write_solution(root, p);
  write_bands(root, p.bands, p.result.y.size());
  if (!p.calibration_weights.empty()) root.set_attr("calibration_weights", p.calibration_weights);
  root.set_attr("xi", p.xi);
  root.set_attr("xi_source", p.xi_source);
  write_closure_check(root, p.closure_check);
  if (!p.calibrated_laws.empty()) write_laws_group(root, "calibrated_laws", p.calibrated_laws);
  root.set_attr("has_measured", p.has_measured);
  if (p.has_measured) write_measured(root, p);
  write_walls_h5(root, p);
}

namespace {
bool has_group(const std::string& filename, const std::string& group) {
  h5::File f(filename, h5::File::Mode::read);
  return f.root().exists(group);
}

std::vector<double> dataset(const h5::Group& g, const char* n) {
  return g.open_dataset(n).read_all<double>();
}

// The run's attributes and /prediction; what files written before an attribute existed lack
// is left at its default (or says so).
void read_solution(const h5::Group& root, PredictionOutput& p) {
  p.closure = root.attr_string("closure");
  p.relations_source = root.attr_string("relations");
  p.weights = root.attr_string("weights");
  p.flow = root.attr_string("flow");
  p.phi_bar = root.attr_double("phi_bar");
  p.kappa = root.attr_double("kappa");
  auto& r = p.result;
  r.P = root.attr_double("P");
  r.c = root.attr_double("c");
  r.residual = root.attr_double("residual");
  r.net_drag = root.attr_double("net_drag");
  r.iterations = static_cast<std::size_t>(root.attr_int("iterations"));
  const auto g = root.open_group("prediction");
  r.y = dataset(g, "y");
  r.U = dataset(g, "U");
  r.phi = dataset(g, "phi");
  r.J = dataset(g, "J");
  r.mu = dataset(g, "mu");
  r.theta = dataset(g, "Theta_s");
  r.sign = dataset(g, "sign");
  if (root.has_attr("start")) p.start = root.attr_string("start");
  if (root.has_attr("drag_length")) {
    p.drag_length = root.attr_double("drag_length");
    p.drag_length_source = root.attr_string("drag_length_source");
  } else {
    p.drag_length_source = "not recorded (prediction written before l_d was)";
  }
  if (root.has_attr("closure_rms_lnJ")) {
    p.closure_rms_lnJ = root.attr_double("closure_rms_lnJ");
    p.closure_n = static_cast<std::size_t>(root.attr_int("closure_n"));
    p.root_rule = root.attr_string("root_rule");
  }
  if (root.has_attr("notes")) {
    const std::string all = root.attr_string("notes");
    std::size_t a = 0;
    while (a < all.size()) {
      const std::size_t b = std::min(all.find('\n', a), all.size());
      p.notes.push_back(all.substr(a, b - a));
      a = b + 1;
    }
  }
}

void read_bands(const h5::Group& root, PredictBands& b) {
  const auto bg = root.open_group("bands");
  b.n_requested = static_cast<std::size_t>(bg.attr_int("n_requested"));
  b.n_ok = static_cast<std::size_t>(bg.attr_int("n_ok"));
  if (bg.has_attr("method")) b.method = bg.attr_string("method");
  b.P_lo = bg.attr_double("P_lo");
  b.P_hi = bg.attr_double("P_hi");
  b.note = bg.attr_string("note");
  b.phi_lo = dataset(bg, "phi_lo");
  b.phi_hi = dataset(bg, "phi_hi");
  b.J_lo = dataset(bg, "J_lo");
  b.J_hi = dataset(bg, "J_hi");
  b.mu_lo = dataset(bg, "mu_lo");
  b.mu_hi = dataset(bg, "mu_hi");
  b.theta_lo = dataset(bg, "Theta_s_lo");
  b.theta_hi = dataset(bg, "Theta_s_hi");
}

void read_measured(const h5::Group& root, PredictionOutput& p) {
  const auto m = root.open_group("measured");
  p.measured_source = m.attr_string("source");
  p.measured_P = m.attr_double("P");
  p.rms_phi = m.attr_double("rms_rel_phi");
  p.rms_J = m.attr_double("rms_rel_J");
  p.rms_mu = m.attr_double("rms_rel_mu");
  p.rms_theta = m.attr_double("rms_rel_Theta_s");
  if (m.has_attr("rms_abs_phi")) p.rms_abs_phi = m.attr_double("rms_abs_phi");
  p.m_y = dataset(m, "y");
  p.m_phi = dataset(m, "phi");
  p.m_J = dataset(m, "J");
  p.m_mu = dataset(m, "mu");
  p.m_theta = dataset(m, "Theta_s");
  p.m_phi_err = dataset(m, "phi_err");
  p.m_J_err = dataset(m, "J_err");
  p.m_mu_err = dataset(m, "mu_err");
  p.m_theta_err = dataset(m, "Theta_s_err");
}

PredictionOutput read_without_laws(const std::string& filename) {
  if (kind_of_result(filename) != "prediction")
    throw InputError(filename + " is not a prediction (densus-analyze predict)");
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  PredictionOutput p;
  read_solution(root, p);
  if (root.exists("bands")) read_bands(root, p.bands);
  if (root.has_attr("xi")) p.xi = root.attr_double("xi");
  if (root.has_attr("xi_source")) p.xi_source = root.attr_string("xi_source");
  p.has_measured = root.attr_int("has_measured") != 0;
  if (p.has_measured) read_measured(root, p);
  read_walls_h5(root, p);
  return p;
}
}  // namespace

PredictionOutput read_prediction_h5(const std::string& filename) {
  PredictionOutput p = read_without_laws(filename);
  // read_laws_h5 opens the file itself: after the first reader has closed it
  if (has_group(filename, "calibrated_laws"))
    p.calibrated_laws = read_laws_h5(filename, "calibrated_laws");
  return p;
}

namespace {
std::string digits(double v, int n) {
  std::ostringstream o;
  o << std::setprecision(n) << v;
  return o.str();
}
// Fraction of measured bins inside [lo, hi], and the count of those whose error bar overlaps it.
std::string inside(const std::vector<double>& lo, const std::vector<double>& hi,
                   const std::vector<double>& m, const std::vector<double>& e) {
  std::size_t in = 0, n = 0, strict = 0;
  for (std::size_t l = 0; l < std::min({lo.size(), hi.size(), m.size()}); ++l) {
    if (!std::isfinite(m[l])) continue;
    const double err = l < e.size() && std::isfinite(e[l]) ? e[l] : 0.0;
    ++n;
    if (m[l] + err >= lo[l] && m[l] - err <= hi[l]) ++in;
    if (m[l] >= lo[l] && m[l] <= hi[l]) ++strict;
  }
  // the fraction of measured values inside (nominal 0.68 for a band that carries the scatter of
  // the data about the closure), then the count with error bars overlapping the band
  return digits(n ? static_cast<double>(strict) / static_cast<double>(n) : std::nan(""), 2) + " (" +
         std::to_string(strict) + "/" + std::to_string(n) + "; " + std::to_string(in) +
         " with error bars)";
}
}  // namespace

std::string prediction_text(const PredictionOutput& p) {
  std::ostringstream s;
  const auto& r = p.result;
  s << "prediction: " << p.flow << " flow, phi_bar = " << format_number(p.phi_bar) << ", "
    << r.y.size() << " bins, closure " << p.closure << " (" << p.weights << " weights, "
    << p.relations_source << ")\n"
    << "  P = " << format_number(r.P) << ", max |residual| = " << format_number(r.residual)
    << " after " << r.iterations << " iterations (" << r.restarts << " restarts, "
    << r.continuation_steps << " continuation steps, start " << p.start
    << "), net drag = " << format_number(r.net_drag) << "\n"
    << "  momentum balance: l_d = " << format_number(p.drag_length) << " (" << p.drag_length_source
    << ")\n"
    << "  Theta_s closure: "
    << (p.xi > 0 ? "nonlocal, Theta_s - xi^2 Theta_s'' = Theta_s^local, xi = " +
                       format_number(p.xi) + " a"
                 : std::string("local (xi = 0)"))
    << (p.xi_source.empty() ? "" : " (" + p.xi_source + ")") << "\n";
  if (p.closure_n > 0)
    s << "  closure (" << p.root_rule << " root of F2) against its own " << p.closure_n
      << " IH points: RMS |ln(J_closure/J)| = " << format_number(p.closure_rms_lnJ) << "\n";
  for (const auto& l : p.notes) s << "  " << l << "\n";
  if (!p.calibrated_laws.empty()) {
    // one line per law, "<law>: <name> = <value> +- <error>, ...": read back by the study report
    s << "  calibrated closure parameters (value +- one sd from the calibration's covariance):\n";
    for (const auto& l : p.calibrated_laws) {
      s << "    " << l.name << ":";
      for (std::size_t k = 0; k < l.value.size() && k < l.names.size(); ++k)
        s << (k ? ", " : " ") << l.names[k] << " = " << digits(l.value[k], 6) << " +- "
          << digits(k < l.error.size() ? l.error[k] : std::nan(""), 3);
      s << "\n";
    }
  }
  const auto& b = p.bands;
  if (b.n_ok >= 2)
    s << "  68 % band from " << b.n_ok << " of " << b.n_requested << " " << b.method << ": P in ["
      << format_number(b.P_lo) << ", " << format_number(b.P_hi) << "]"
      << (b.note.empty() ? "" : "; " + b.note) << "\n";
  if (b.n_ok >= 2) {
    // A band without the closure's scatter (e.g. read back from a prediction file, which
    // does not keep it) is still a band: only the scatter line is left out.
    if (b.with_scatter)
      s << "  closure scatter in the band (RMS ln, J / mu / Theta_s, over " << b.scatter.n_points
        << " IH points of " << b.scatter.n_sets << " runs): between runs "
        << digits(b.scatter.between[0], 3) << " / " << digits(b.scatter.between[1], 3) << " / "
        << digits(b.scatter.between[2], 3) << ", within a run " << digits(b.scatter.within[0], 3)
        << " / " << digits(b.scatter.within[1], 3) << " / " << digits(b.scatter.within[2], 3)
        << "\n";
  } else if (b.n_requested > 0) {
    s << "  no band: " << b.n_ok << " of " << b.n_requested << " replicas solved"
      << (b.note.empty() ? "" : "; " + b.note) << "\n";
  }
  if (p.has_measured) {
    s << "  against " << p.measured_source << " (measured P = " << format_number(p.measured_P)
      << ", P error " << format_number(100 * (r.P / p.measured_P - 1))
      << " %): RMS absolute error phi " << format_number(p.rms_abs_phi) << "; RMS relative error J "
      << format_number(p.rms_J) << ", mu " << format_number(p.rms_mu) << ", Theta_s "
      << format_number(p.rms_theta) << "\n";
    if (b.n_ok >= 2)
      s << "  measured bins inside the band (fraction of values; nominal 0.68): phi "
        << inside(b.phi_lo, b.phi_hi, p.m_phi, p.m_phi_err) << ", J "
        << inside(b.J_lo, b.J_hi, p.m_J, p.m_J_err) << ", mu "
        << inside(b.mu_lo, b.mu_hi, p.m_mu, p.m_mu_err) << ", Theta_s "
        << inside(b.theta_lo, b.theta_hi, p.m_theta, p.m_theta_err) << "; P "
        << (p.measured_P >= b.P_lo && p.measured_P <= b.P_hi ? "inside" : "outside") << "\n";
  }
  s << walls_text(p);
  return s.str();
}

std::string write_prediction_files(const std::string& prefix, const PredictionOutput& p) {
  write_prediction_h5(prefix + ".h5", p);
  const auto& r = p.result;
  const auto& bd = p.bands;
  std::vector<std::string> names = {"y", "U", "phi", "J", "mu", "Theta_s"};
  std::vector<std::vector<double>> cols = {r.y, r.U, r.phi, r.J, r.mu, r.theta};
  if (bd.n_ok >= 2) {
    for (const char* c :
         {"phi_lo", "phi_hi", "J_lo", "J_hi", "mu_lo", "mu_hi", "Theta_s_lo", "Theta_s_hi"})
      names.push_back(c);
    for (const auto* v : {&bd.phi_lo, &bd.phi_hi, &bd.J_lo, &bd.J_hi, &bd.mu_lo, &bd.mu_hi,
                          &bd.theta_lo, &bd.theta_hi})
      cols.push_back(*v);
  }
  add_wall_columns(p, names, cols);
  write_csv(prefix + ".csv", names, cols);
  write_interval_check_csv(prefix + "_closure_check.csv", p.closure_check);
  const auto text = prediction_text(p) + interval_check_text(p.closure_check);
  write_text(prefix + ".txt", text);
  return text;
}

}  // namespace densus::analysis
