#include "results_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"

namespace densus::analysis {

void write_laws_group(const h5::Group& root, const std::string& group,
                      const std::vector<LawFit>& fits);

void write_points_h5(const std::string& filename, const std::string& kind,
                     const std::vector<Point>& pts, const std::vector<LawFit>& fits) {
  h5::File f(filename, h5::File::Mode::create);
  const auto root = f.root();
  root.set_attr("densus_analysis", kind);
  root.set_attr("format_version", std::int64_t{1});
  const auto pg = root.create_group("points");
  const hsize_t n = pts.size();
  auto col = [&](const char* name, auto get) {
    std::vector<double> v;
    for (const auto& p : pts) v.push_back(get(p));
    pg.write(name, v.data(), {n});
  };
  col("phi", [](const Point& p) { return p.phi; });
  col("J", [](const Point& p) { return p.J; });
  col("mu", [](const Point& p) { return p.mu; });
  col("Theta_s", [](const Point& p) { return p.theta; });
  col("phi_err", [](const Point& p) { return p.phi_err; });
  col("J_err", [](const Point& p) { return p.J_err; });
  col("mu_err", [](const Point& p) { return p.mu_err; });
  col("Theta_s_err", [](const Point& p) { return p.theta_err; });
  col("homogeneous", [](const Point& p) { return p.homogeneous ? 1.0 : 0.0; });
  col("set", [](const Point& p) { return static_cast<double>(p.set); });
  col("y", [](const Point& p) { return p.y; });
  write_laws_group(root, "laws", fits);
}

void write_laws_group(const h5::Group& root, const std::string& group,
                      const std::vector<LawFit>& fits) {
  const auto lg = root.create_group(group);
  for (const auto& l : fits) {
    const auto g = lg.create_group(l.name);
    g.set_attr("formula", l.formula);
    std::string names;
    for (const auto& nm : l.names) {
      if (!names.empty()) names.push_back(',');
      names.append(nm);
    }
    g.set_attr("names", names);
    g.set_attr("value", l.value);
    std::string fixed_names;
    for (const auto& nm : l.fixed_names) {
      if (!fixed_names.empty()) fixed_names.push_back(',');
      fixed_names.append(nm);
    }
    g.set_attr("fixed_names", fixed_names);
    if (!l.fixed.empty()) g.set_attr("fixed", l.fixed);
    g.set_attr("error", l.error);
    g.set_attr("chi2", l.chi2);
    g.set_attr("chi2_red", l.chi2_red);
    g.set_attr("n_points", static_cast<std::int64_t>(l.n_points));
    g.set_attr("weighted", l.weighted);
    g.set_attr("converged", l.converged);
    g.set_attr("message", l.message);
  }
}

std::string kind_of_result(const std::string& filename) {
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  if (!root.has_attr("densus_analysis"))
    throw InputError(filename +
                     " is not a densus-analyze result file (root attribute "
                     "densus_analysis missing)");
  return root.attr_string("densus_analysis");
}

std::vector<LawFit> read_laws_h5(const std::string& filename, const std::string& group) {
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  if (!root.exists(group)) throw InputError(filename + ": group /" + group + " missing");
  const auto lg = root.open_group(group);
  std::vector<LawFit> out;
  for (const auto& name : lg.children()) {
    const auto g = lg.open_group(name);
    LawFit l;
    l.name = name;
    l.formula = g.attr_string("formula");
    l.value = g.attr_doubles("value");
    l.error = g.attr_doubles("error");
    l.chi2 = g.attr_double("chi2");
    l.chi2_red = g.attr_double("chi2_red");
    l.n_points = static_cast<std::size_t>(g.attr_int("n_points"));
    l.weighted = g.attr_int("weighted") != 0;
    l.converged = g.attr_int("converged") != 0;
    l.message = g.attr_string("message");
    std::stringstream names(g.attr_string("names"));  // comma-separated
    for (std::string item; std::getline(names, item, ',');) l.names.push_back(item);
    if (g.has_attr("fixed_names")) {
      std::stringstream fn(g.attr_string("fixed_names"));
      for (std::string item; std::getline(fn, item, ',');) l.fixed_names.push_back(item);
      if (!l.fixed_names.empty()) l.fixed = g.attr_doubles("fixed");
    }
    out.push_back(l);
  }
  return out;
}

std::vector<Point> read_points_h5(const std::string& filename) {
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  if (!root.exists("points")) throw InputError(filename + ": group /points missing");
  const auto g = root.open_group("points");
  auto get = [&](const char* n) { return g.open_dataset(n).read_all<double>(); };
  const auto phi = get("phi"), J = get("J"), mu = get("mu"), th = get("Theta_s"),
             ep = get("phi_err"), eJ = get("J_err"), em = get("mu_err"), et = get("Theta_s_err"),
             h = get("homogeneous"), s = get("set"), y = get("y");
  std::vector<Point> out(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) {
    out[i].phi = phi[i];
    out[i].J = J[i];
    out[i].mu = mu[i];
    out[i].theta = th[i];
    out[i].phi_err = ep[i];
    out[i].J_err = eJ[i];
    out[i].mu_err = em[i];
    out[i].theta_err = et[i];
    out[i].homogeneous = h[i] != 0;
    out[i].set = static_cast<int>(s[i]);
    out[i].y = y[i];
  }
  return out;
}

std::string laws_text(const std::vector<LawFit>& fits) {
  std::ostringstream s;
  for (const auto& l : fits) {
    s << "[" << l.name << "] " << l.formula << "   (" << l.n_points << " points, "
      << (l.weighted ? "weighted" : "unweighted, errors scaled by chi2_red")
      << ", chi2_red = " << format_number(l.chi2_red) << ", " << l.message << ")\n";
    for (std::size_t k = 0; k < l.value.size(); ++k) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "    %-10s = %12.6g +- %.3g\n",
                    k < l.names.size() ? l.names[k].c_str() : "?", l.value[k], l.error[k]);
      s << buf;
    }
    for (std::size_t k = 0; k < l.fixed.size() && k < l.fixed_names.size(); ++k)
      s << "    " << l.fixed_names[k] << " = " << format_number(l.fixed[k]) << " (fixed)\n";
  }
  return s.str();
}

Json laws_json_object(const std::vector<LawFit>& fits) {
  Json laws;
  for (const auto& l : fits) {
    Json j;
    j.str("formula", l.formula);
    for (std::size_t k = 0; k < l.value.size(); ++k) {
      Json p;
      p.num("value", l.value[k]).num("error", l.error[k]);
      std::string key = k < l.names.size() ? l.names[k] : std::string("p");
      if (k >= l.names.size()) key.append(std::to_string(k));
      j.obj(key, p);
    }
    for (std::size_t k = 0; k < l.fixed.size() && k < l.fixed_names.size(); ++k)
      j.num(l.fixed_names[k] + " (fixed)", l.fixed[k]);
    j.num("chi2", l.chi2)
        .num("chi2_red", l.chi2_red)
        .num("n_points", static_cast<double>(l.n_points));
    j.str("status", l.message);
    laws.obj(l.name, j);
  }
  return laws;
}

std::string laws_json(const std::vector<LawFit>& fits, std::size_t n_points, bool weighted) {
  Json root;
  root.str("densus_analysis", "fit");
  root.num("n_points", static_cast<double>(n_points));
  root.str("weighting", weighted ? "errors" : "unit, covariance scaled by chi2_red");
  root.obj("laws", laws_json_object(fits));
  return root.dump() + "\n";
}

}  // namespace densus::analysis

namespace densus::analysis {

void write_collapse_h5(const std::string& filename, const CollapseOutput& c) {
  write_points_h5(filename, "collapse", c.points, c.laws_paper);
  h5::File f(filename, h5::File::Mode::read_write);
  const auto root = f.root();
  root.set_attr("system", c.system);
  root.set_attr("phi_JH", c.phi_JH);
  write_laws_group(root, "laws_optimum", c.laws_optimum);
  const auto og = root.create_group("optimum");
  for (const auto& o : c.optima) {
    const auto g = og.create_group(o.relation);
    g.set_attr("weight_name", o.weight_name);
    g.set_attr("paper_value", o.paper_value);
    g.set_attr("optimum", o.optimum);
    g.set_attr("S_paper", o.S_paper);
    g.set_attr("S_min", o.S_min);
    g.set_attr("S1_low", o.lo_S1);
    g.set_attr("S1_high", o.hi_S1);
    g.set_attr("bootstrap_sd", o.bootstrap_sd);
    g.set_attr("n_bootstrap", static_cast<std::int64_t>(o.n_boot));
    g.set_attr("bootstrap_method", o.bootstrap_method);
    g.set_attr("n_used", static_cast<std::int64_t>(o.n_used));
    g.write("scan_weight", o.scan_w.data(), {o.scan_w.size()});
    g.write("scan_S", o.scan_S.data(), {o.scan_S.size()});
  }
  const auto& k = c.closure_constraint;
  if (k.checked) {
    const auto g = root.create_group("closure_constraint");
    g.set_attr("moved", k.moved);
    g.set_attr("feasible", k.feasible);
    g.set_attr("outside_S1", k.outside_S1);
    g.set_attr("r_free", k.free.r);
    g.set_attr("s_free", k.free.s);
    g.set_attr("r", k.constrained.r);
    g.set_attr("s", k.constrained.s);
    g.set_attr("S_F3_min", k.S_F3_min);
    g.set_attr("S_F1b_min", k.S_F1b_min);
    g.set_attr("S_F3", k.S_F3);
    g.set_attr("S_F1b", k.S_F1b);
    g.set_attr("margin_free", k.margin_free);
    g.set_attr("margin", k.margin);
    g.set_attr("note", k.note);
  }
  if (!c.laws_optimum_free.empty())
    write_laws_group(root, "laws_optimum_free", c.laws_optimum_free);
  if (std::isfinite(c.drag_length)) root.set_attr("drag_length", c.drag_length);
  root.set_attr("drag_length_source", c.drag_length_source);
}

CollapseOutput read_collapse_h5(const std::string& filename) {
  if (kind_of_result(filename) != "collapse")
    throw InputError(filename + " is not a collapse result (densus-analyze collapse)");
  CollapseOutput c;
  c.points = read_points_h5(filename);
  c.laws_paper = read_laws_h5(filename, "laws");
  c.laws_optimum = read_laws_h5(filename, "laws_optimum");
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  c.system = root.attr_string("system");
  c.phi_JH = root.attr_double("phi_JH");
  const auto og = root.open_group("optimum");
  for (const auto& name : og.children()) {
    const auto g = og.open_group(name);
    OptimumResult o;
    o.relation = name;
    o.weight_name = g.attr_string("weight_name");
    o.paper_value = g.attr_double("paper_value");
    o.optimum = g.attr_double("optimum");
    o.S_paper = g.attr_double("S_paper");
    o.S_min = g.attr_double("S_min");
    o.lo_S1 = g.attr_double("S1_low");
    o.hi_S1 = g.attr_double("S1_high");
    o.bootstrap_sd = g.attr_double("bootstrap_sd");
    o.n_boot = static_cast<std::size_t>(g.attr_int("n_bootstrap"));
    if (g.has_attr("bootstrap_method")) o.bootstrap_method = g.attr_string("bootstrap_method");
    o.n_used = static_cast<std::size_t>(g.attr_int("n_used"));
    o.scan_w = g.open_dataset("scan_weight").read_all<double>();
    o.scan_S = g.open_dataset("scan_S").read_all<double>();
    c.optima.push_back(o);
  }
  if (root.exists("closure_constraint")) {
    const auto g = root.open_group("closure_constraint");
    auto& k = c.closure_constraint;
    k.checked = true;
    k.moved = g.attr_int("moved") != 0;
    k.feasible = g.attr_int("feasible") != 0;
    k.outside_S1 = g.attr_int("outside_S1") != 0;
    k.free.r = g.attr_double("r_free");
    k.free.s = g.attr_double("s_free");
    k.constrained.r = g.attr_double("r");
    k.constrained.s = g.attr_double("s");
    k.S_F3_min = g.attr_double("S_F3_min");
    k.S_F1b_min = g.attr_double("S_F1b_min");
    k.S_F3 = g.attr_double("S_F3");
    k.S_F1b = g.attr_double("S_F1b");
    k.margin_free = g.attr_doubles("margin_free");
    k.margin = g.attr_doubles("margin");
    k.note = g.attr_string("note");
  }
  if (root.exists("laws_optimum_free"))
    c.laws_optimum_free = read_laws_h5(filename, "laws_optimum_free");
  if (root.has_attr("drag_length")) c.drag_length = root.attr_double("drag_length");
  c.drag_length_source = root.has_attr("drag_length_source")
                             ? root.attr_string("drag_length_source")
                             : "not recorded (collapse result written before l_d was carried)";
  return c;
}

std::string collapse_text(const CollapseOutput& c) {
  std::ostringstream s;
  s << "system: " << c.system << ", " << c.points.size()
    << " state points, phi_J^H = " << format_number(c.phi_JH)
    << "\n\nmaster curves with the paper's weights:\n"
    << laws_text(c.laws_paper) << "\noptimised weights (Houdayer-Hartmann quality S):\n";
  for (const auto& o : c.optima) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "  %-4s %s = %.4f  (S+1 interval [%.4f, %.4f], bootstrap sd %.3g over %zu)"
                  "  S_min = %.4g;  paper %s = %.3g: S = %.4g (%.2fx S_min)\n",
                  o.relation.c_str(), o.weight_name.c_str(), o.optimum, o.lo_S1, o.hi_S1,
                  o.bootstrap_sd, o.n_boot, o.S_min, o.weight_name.c_str(), o.paper_value,
                  o.S_paper, o.S_paper / o.S_min);
    s << buf;
    if (!o.bootstrap_method.empty()) s << "       bootstrap: " << o.bootstrap_method << "\n";
    const double tol = 1e-3 * (o.scan_w.empty() ? 1.0 : o.scan_w.back() - o.scan_w.front());
    if (!o.scan_w.empty() &&
        (o.optimum - o.scan_w.front() < tol || o.scan_w.back() - o.optimum < tol))
      s << "       warning: the optimum lies at the edge of the search range [" << o.scan_w.front()
        << ", " << o.scan_w.back() << "]: the collapse does not constrain " << o.weight_name
        << "\n";
  }
  const auto& k = c.closure_constraint;
  auto margins = [](const std::vector<double>& m) {
    std::string t;
    for (const double x : m) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.3f", t.empty() ? "" : ", ", x);
      t += b;
    }
    return t;
  };
  if (k.checked) {
    // margins >= 0 on every F2 branch: the calibrated F1b closure is invertible
    s << "  F1b closure: F2 slope margins (>= 0: invertible, closure_weights.hpp) paper weights "
      << margins(f1b_invertibility_margins(c.laws_paper)) << "; optimised "
      << margins(k.margin_free) << "\n";
    if (k.moved)
      s << "  F1b closure: " << k.note
        << (k.feasible ? "; margins " + margins(k.margin) : std::string()) << "\n";
  }
  s << "\nmomentum-balance length l_d = "
    << (std::isfinite(c.drag_length) ? format_number(c.drag_length) : std::string("unknown"))
    << " (" << c.drag_length_source << ")\n";
  s << "\nmaster curves with the optimised weights"
    << (k.moved && k.feasible ? " (constrained: the F1b closure invertible)" : "") << ":\n"
    << laws_text(c.laws_optimum);
  bool any = false;
  for (const auto* laws : {&c.laws_paper, &c.laws_optimum})
    for (const auto& l : *laws)
      for (const auto& w : unconstrained_parameters(l, c.points, c.phi_JH)) {
        if (!any) s << "\nwarning: parameters the data do not constrain (predict refuses them):\n";
        any = true;
        s << "  " << (laws == &c.laws_paper ? "paper weights:   " : "optimum weights: ") << w
          << "\n";
      }
  return s.str();
}

std::string collapse_json(const CollapseOutput& c) {
  Json root;
  root.str("densus_analysis", "collapse");
  root.str("system", c.system);
  root.num("n_points", static_cast<double>(c.points.size()));
  root.num("phi_JH", c.phi_JH);
  root.num("drag_length", c.drag_length);
  root.str("drag_length_source", c.drag_length_source);
  root.obj("master_curves_paper_weights", laws_json_object(c.laws_paper));
  root.obj("master_curves_optimised_weights", laws_json_object(c.laws_optimum));
  Json opt;
  for (const auto& o : c.optima) {
    Json j;
    j.str("weight", o.weight_name)
        .num("optimum", o.optimum)
        .nums("S_plus_1_interval", {o.lo_S1, o.hi_S1})
        .num("bootstrap_sd", o.bootstrap_sd)
        .str("bootstrap_method", o.bootstrap_method)
        .num("S_min", o.S_min)
        .num("paper_value", o.paper_value)
        .num("S_at_paper_value", o.S_paper)
        .num("S_paper_over_S_min", o.S_paper / o.S_min);
    opt.obj(o.relation, j);
  }
  root.obj("optimised_weights", opt);
  const auto& k = c.closure_constraint;
  if (k.checked) {
    Json j;
    j.num("moved", k.moved ? 1 : 0)
        .num("feasible", k.feasible ? 1 : 0)
        .num("outside_S_plus_1", k.outside_S1 ? 1 : 0)
        .nums("r_s_free", {k.free.r, k.free.s})
        .nums("r_s", {k.constrained.r, k.constrained.s})
        .num("S_F3_over_S_min", k.S_F3 / k.S_F3_min)
        .num("S_F1b_over_S_min", k.S_F1b / k.S_F1b_min)
        .nums("slope_margins_free", k.margin_free)
        .nums("slope_margins", k.margin)
        .str("note", k.note);
    root.obj("closure_constraint", j);
  }
  return root.dump() + "\n";
}

}  // namespace densus::analysis

namespace densus::analysis {

void write_prediction_h5(const std::string& filename, const PredictionOutput& p) {
  h5::File f(filename, h5::File::Mode::create);
  const auto root = f.root();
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
  {
    std::string notes;
    for (const auto& l : p.notes) notes += (notes.empty() ? "" : "\n") + l;
    if (!notes.empty()) root.set_attr("notes", notes);
  }
  const auto& b = p.bands;
  if (b.n_ok >= 2 && b.phi_lo.size() == n) {  // 68 % bands, /bands/<quantity>_{lo,hi}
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
  if (!p.calibration_weights.empty()) root.set_attr("calibration_weights", p.calibration_weights);
  if (!p.closure_check.empty()) {  // closure/data per phi interval, one row per interval
    const auto cg = root.create_group("closure_check");
    const hsize_t m = p.closure_check.size();
    std::vector<double> cols[10];
    for (const auto& i : p.closure_check) {
      const double row[10] = {
          i.phi_lo, i.phi_hi, static_cast<double>(i.n), i.J, i.mu, i.theta, i.rJ,
          i.rmu,    i.rtheta, i.flowing ? 1.0 : 0.0};
      for (int k = 0; k < 10; ++k) cols[k].push_back(row[k]);
    }
    const char* names[10] = {"phi_lo",       "phi_hi",  "n",        "J_data",        "mu_data",
                             "Theta_s_data", "J_ratio", "mu_ratio", "Theta_s_ratio", "flowing"};
    for (int k = 0; k < 10; ++k) cg.write(names[k], cols[k].data(), {m});
  }
  root.set_attr("has_measured", p.has_measured);
  if (p.has_measured) {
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
}

PredictionOutput read_prediction_h5(const std::string& filename) {
  if (kind_of_result(filename) != "prediction")
    throw InputError(filename + " is not a prediction (densus-analyze predict)");
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  PredictionOutput p;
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
  auto get = [](const h5::Group& gg, const char* n) {
    return gg.open_dataset(n).read_all<double>();
  };
  r.y = get(g, "y");
  r.U = get(g, "U");
  r.phi = get(g, "phi");
  r.J = get(g, "J");
  r.mu = get(g, "mu");
  r.theta = get(g, "Theta_s");
  r.sign = get(g, "sign");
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
  if (root.exists("bands")) {
    const auto bg = root.open_group("bands");
    auto& b = p.bands;
    b.n_requested = static_cast<std::size_t>(bg.attr_int("n_requested"));
    b.n_ok = static_cast<std::size_t>(bg.attr_int("n_ok"));
    if (bg.has_attr("method")) b.method = bg.attr_string("method");
    b.P_lo = bg.attr_double("P_lo");
    b.P_hi = bg.attr_double("P_hi");
    b.note = bg.attr_string("note");
    b.phi_lo = get(bg, "phi_lo");
    b.phi_hi = get(bg, "phi_hi");
    b.J_lo = get(bg, "J_lo");
    b.J_hi = get(bg, "J_hi");
    b.mu_lo = get(bg, "mu_lo");
    b.mu_hi = get(bg, "mu_hi");
    b.theta_lo = get(bg, "Theta_s_lo");
    b.theta_hi = get(bg, "Theta_s_hi");
  }
  p.has_measured = root.attr_int("has_measured") != 0;
  if (p.has_measured) {
    const auto m = root.open_group("measured");
    p.measured_source = m.attr_string("source");
    p.measured_P = m.attr_double("P");
    p.rms_phi = m.attr_double("rms_rel_phi");
    p.rms_J = m.attr_double("rms_rel_J");
    p.rms_mu = m.attr_double("rms_rel_mu");
    p.rms_theta = m.attr_double("rms_rel_Theta_s");
    if (m.has_attr("rms_abs_phi")) p.rms_abs_phi = m.attr_double("rms_abs_phi");
    p.m_y = get(m, "y");
    p.m_phi = get(m, "phi");
    p.m_J = get(m, "J");
    p.m_mu = get(m, "mu");
    p.m_theta = get(m, "Theta_s");
    p.m_phi_err = get(m, "phi_err");
    p.m_J_err = get(m, "J_err");
    p.m_mu_err = get(m, "mu_err");
    p.m_theta_err = get(m, "Theta_s_err");
  }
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
    << ")\n";
  if (p.closure_n > 0)
    s << "  closure (" << p.root_rule << " root of F2) against its own " << p.closure_n
      << " IH points: RMS |ln(J_closure/J)| = " << format_number(p.closure_rms_lnJ) << "\n";
  for (const auto& l : p.notes) s << "  " << l << "\n";
  const auto& b = p.bands;
  if (b.n_ok >= 2)
    s << "  68 % band from " << b.n_ok << " of " << b.n_requested << " " << b.method << ": P in ["
      << format_number(b.P_lo) << ", " << format_number(b.P_hi) << "]"
      << (b.note.empty() ? "" : "; " + b.note) << "\n";
  if (b.n_ok >= 2 && b.with_scatter)
    s << "  closure scatter in the band (RMS ln, J / mu / Theta_s, over " << b.scatter.n_points
      << " IH points of " << b.scatter.n_sets << " runs): between runs "
      << digits(b.scatter.between[0], 3) << " / " << digits(b.scatter.between[1], 3) << " / "
      << digits(b.scatter.between[2], 3) << ", within a run " << digits(b.scatter.within[0], 3)
      << " / " << digits(b.scatter.within[1], 3) << " / " << digits(b.scatter.within[2], 3) << "\n";
  else if (b.n_requested > 0)
    s << "  no band: " << b.n_ok << " of " << b.n_requested << " replicas solved"
      << (b.note.empty() ? "" : "; " + b.note) << "\n";
  if (p.has_measured) {
    s << "  against " << p.measured_source << " (measured P = " << format_number(p.measured_P)
      << ", P error " << format_number(100 * (r.P / p.measured_P - 1))
      << " %): RMS absolute error phi " << format_number(p.rms_abs_phi)
      << "; RMS relative error phi " << format_number(p.rms_phi) << ", J " << format_number(p.rms_J)
      << ", mu " << format_number(p.rms_mu) << ", Theta_s " << format_number(p.rms_theta) << "\n";
    if (b.n_ok >= 2)
      s << "  measured bins inside the band (fraction of values; nominal 0.68): phi "
        << inside(b.phi_lo, b.phi_hi, p.m_phi, p.m_phi_err) << ", J "
        << inside(b.J_lo, b.J_hi, p.m_J, p.m_J_err) << ", mu "
        << inside(b.mu_lo, b.mu_hi, p.m_mu, p.m_mu_err) << ", Theta_s "
        << inside(b.theta_lo, b.theta_hi, p.m_theta, p.m_theta_err) << "; P "
        << (p.measured_P >= b.P_lo && p.measured_P <= b.P_hi ? "inside" : "outside") << "\n";
  }
  return s.str();
}

}  // namespace densus::analysis
