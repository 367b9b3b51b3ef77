#include "predict/closure_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/text_io.hpp"

namespace densus::analysis {

std::vector<IntervalCheck> closure_interval_check(const Closure& cl, const std::vector<Point>& pts,
                                                  double phi_JH, double width) {
  struct Sum {
    std::size_t n = 0;
    double lJ = 0, lmu = 0, lth = 0, cJ = 0, cmu = 0, cth = 0;
  };
  std::map<long, Sum> by;
  for (const auto& p : pts) {
    if (!(p.J > 0 && p.mu > 0 && p.theta > 0 && std::isfinite(p.phi))) continue;
    double J, mu, th;
    if (!cl.eval(p.phi, J, mu, th) || !(J > 0 && mu > 0 && th > 0)) continue;
    auto& s = by[static_cast<long>(std::floor(p.phi / width))];
    ++s.n;
    s.lJ += std::log(p.J);
    s.lmu += std::log(p.mu);
    s.lth += std::log(p.theta);
    s.cJ += std::log(J);
    s.cmu += std::log(mu);
    s.cth += std::log(th);
  }
  std::vector<IntervalCheck> out;
  for (const auto& [k, s] : by) {
    IntervalCheck c;
    c.phi_lo = static_cast<double>(k) * width;
    c.phi_hi = c.phi_lo + width;
    c.n = s.n;
    const double n = static_cast<double>(s.n);
    c.J = std::exp(s.lJ / n);
    c.mu = std::exp(s.lmu / n);
    c.theta = std::exp(s.lth / n);
    c.rJ = std::exp((s.cJ - s.lJ) / n);
    c.rmu = std::exp((s.cmu - s.lmu) / n);
    c.rtheta = std::exp((s.cth - s.lth) / n);
    c.flowing = s.n >= kCheckMinPoints && (!std::isfinite(phi_JH) || c.phi_lo + width / 2 < phi_JH);
    out.push_back(c);
  }
  return out;
}

double worst_flowing_ratio(const std::vector<IntervalCheck>& c) {
  double w = -1;
  for (const auto& i : c)
    if (i.flowing)
      for (double r : {i.rJ, i.rmu, i.rtheta}) w = std::max(w, std::abs(std::log(r)));
  return w < 0 ? std::nan("") : std::exp(w);
}

std::string interval_check_text(const std::vector<IntervalCheck>& c) {
  std::string s =
      "closure against the measured points (H and IH), per phi interval: closure/data of the "
      "geometric means\n  phi             n   J data     J ratio  mu ratio  Theta_s ratio\n";
  char line[160];
  for (const auto& i : c) {
    std::snprintf(line, sizeof line, "  %.3f-%.3f %5zu   %-10.3g %7.3f  %8.3f  %13.3f%s\n",
                  i.phi_lo, i.phi_hi, i.n, i.J, i.rJ, i.rmu, i.rtheta,
                  i.flowing ? "" : "   (not flowing range)");
    s += line;
  }
  const double w = worst_flowing_ratio(c);
  s += "  flowing range (below phi_J^H, >= " + std::to_string(kCheckMinPoints) +
       " points): largest miss a factor " + format_number(w) + "\n";
  return s;
}

void write_interval_check_csv(const std::string& filename, const std::vector<IntervalCheck>& c) {
  std::vector<double> lo, hi, n, J, mu, th, rJ, rmu, rth, fl;
  for (const auto& i : c) {
    lo.push_back(i.phi_lo);
    hi.push_back(i.phi_hi);
    n.push_back(static_cast<double>(i.n));
    J.push_back(i.J);
    mu.push_back(i.mu);
    th.push_back(i.theta);
    rJ.push_back(i.rJ);
    rmu.push_back(i.rmu);
    rth.push_back(i.rtheta);
    fl.push_back(i.flowing ? 1 : 0);
  }
  write_csv(filename,
            {"phi_lo", "phi_hi", "n", "J_data", "mu_data", "Theta_s_data", "J_ratio", "mu_ratio",
             "Theta_s_ratio", "flowing"},
            {lo, hi, n, J, mu, th, rJ, rmu, rth, fl});
}

}  // namespace densus::analysis
