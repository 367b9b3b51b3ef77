#include "output/collapse_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"
#include "laws/master_curves.hpp"
#include "output/fit_results.hpp"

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
