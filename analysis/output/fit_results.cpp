#include "output/fit_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"

namespace densus::analysis {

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
