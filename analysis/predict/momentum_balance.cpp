#include "predict/momentum_balance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

double relative_residual(const BalanceResult& b, double ld) {
  double rr = 0, dd = 0;
  for (std::size_t k = 0; k < b.y.size(); ++k) {
    const double d = b.drag_unit[k] / ld;
    rr += (b.dsigma_dy[k] - d) * (b.dsigma_dy[k] - d);
    dd += d * d;
  }
  return dd > 0 ? std::sqrt(rr / dd) : std::nan("");
}

double relative_noise(const BalanceResult& b, double ld) {
  double ee = 0, dd = 0;
  for (std::size_t k = 0; k < b.y.size(); ++k) {
    const double d = b.drag_unit[k] / ld, ed = b.drag_unit_err[k] / ld;
    ee += b.residual_err[k] * b.residual_err[k] + ed * ed;
    dd += d * d;
  }
  return dd > 0 ? std::sqrt(ee / dd) : std::nan("");
}

BalanceResult check_balance(const ProfileResult& r, const std::vector<double>& U) {
  const std::size_t nb = r.y.size();
  if (nb < 4)
    throw InputError("balance: the profile has " + std::to_string(nb) + " bins; needs >= 4");
  if (U.size() != nb) throw InputError("balance: the flow has the wrong number of bins");
  const double w = r.geometry.width(), c = 9 * r.eta / (2 * r.a * r.a);
  BalanceResult b;
  b.y = r.y;
  b.U = U;
  b.ux = r.ux.value;
  b.phi = r.phi.value;
  b.ld_derived = r.drag_length;
  std::vector<double> sxy(nb), sxy_err(nb), var_d(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    sxy[k] = r.sigma[9 * k + 1];
    sxy_err[k] = r.sigma_err[9 * k + 1];
  }
  b.dsigma_dy.resize(nb);
  b.drag_unit.resize(nb);
  b.residual_err.resize(nb);
  b.drag_unit_err.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const std::size_t up = (k + 1) % nb, dn = (k + nb - 1) % nb;
    b.dsigma_dy[k] = (sxy[up] - sxy[dn]) / (2 * w);
    b.residual_err[k] = std::hypot(sxy_err[up], sxy_err[dn]) / (2 * w);
    const double slip = r.ux.value[k] - U[k], phi = r.phi.value[k];
    // an empty bin (no particle in any frame) has no velocity: it carries no drag
    const bool empty = !std::isfinite(slip);
    b.drag_unit[k] = empty ? 0.0 : c * phi * slip;
    var_d[k] = empty ? 0.0
                     : c * c *
                           (slip * slip * r.phi.error[k] * r.phi.error[k] +
                            phi * phi * r.ux.error[k] * r.ux.error[k]);
    b.drag_unit_err[k] = std::sqrt(var_d[k]);
  }
  // integrated balance: G at the bin centres (midpoint rule from y = 0), its variance summed
  // over the bins below (bins independent)
  std::vector<double> G(nb), var_G(nb);
  double cum = 0, cum_var = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    G[k] = w * (cum + b.drag_unit[k] / 2);
    var_G[k] = w * w * (cum_var + var_d[k] / 4);
    cum += b.drag_unit[k];
    cum_var += var_d[k];
  }
  // straight line sigma = C + beta G, beta = 1/l_d, by ordinary least squares: the bins'
  // stress errors span orders of magnitude and some are underestimated (chi2/dof up to 1e5 on
  // a nearly jammed run), so weighting by them would let a few bins set l_d. beta = sum c_k
  // sigma_k; its error propagates the profile errors through the c_k, or is the scatter of the
  // bins about the line where that is larger.
  double Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  const double S = static_cast<double>(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    Sx += G[k];
    Sy += sxy[k];
    Sxx += G[k] * G[k];
    Sxy += G[k] * sxy[k];
  }
  const double det = S * Sxx - Sx * Sx;
  if (!(det > 0)) throw InputError("balance: the drag is zero in every bin (u_x = U?)");
  const double beta = (S * Sxy - Sx * Sy) / det, C = (Sxx * Sy - Sx * Sxy) / det;
  double var_prop = 0, ss = 0, chi2 = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double ck = (S * G[k] - Sx) / det;
    const double v = sxy_err[k] * sxy_err[k] + beta * beta * var_G[k];
    var_prop += ck * ck * v;
    const double e = sxy[k] - C - beta * G[k];
    ss += e * e;
    chi2 += v > 0 ? e * e / v : 0.0;
  }
  const double var_scatter = ss / (S - 2) * S / det;
  b.chi2_dof = chi2 / (S - 2);
  const double sd_beta = std::sqrt(std::max(var_prop, var_scatter));
  b.offset = C;
  b.ld_fit = 1 / beta;
  b.ld_fit_err = sd_beta / (beta * beta);
  b.rel_residual_fit = relative_residual(b, b.ld_fit);
  if (std::isfinite(b.ld_derived)) b.rel_residual_derived = relative_residual(b, b.ld_derived);
  b.rel_noise = relative_noise(b, std::isfinite(b.ld_derived) ? b.ld_derived : b.ld_fit);
  return b;
}

std::vector<double> sinusoidal_flow(const std::vector<double>& y, double kappa, double ly) {
  std::vector<double> U(y.size());
  for (std::size_t k = 0; k < y.size(); ++k)
    U[k] = kappa * std::sin(2 * std::numbers::pi * y[k] / ly);
  return U;
}

std::vector<double> tabulated_flow(const std::vector<double>& y, const std::vector<double>& ty,
                                   const std::vector<double>& tu, double ly) {
  const std::size_t n = ty.size();
  if (n < 2 || tu.size() != n) throw InputError("balance: the flow table needs >= 2 rows y, U");
  std::vector<double> U(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    double x = std::fmod(y[k], ly);
    if (x < 0) x += ly;
    // first table point above x; the neighbours wrap around the period
    const std::size_t hi =
        static_cast<std::size_t>(std::upper_bound(ty.begin(), ty.end(), x) - ty.begin());
    const std::size_t up = hi % n, lo = (hi + n - 1) % n;
    const double ylo = hi == 0 ? ty[lo] - ly : ty[lo], yhi = hi == n ? ty[up] + ly : ty[up];
    const double t = yhi > ylo ? (x - ylo) / (yhi - ylo) : 0.0;
    U[k] = tu[lo] + t * (tu[up] - tu[lo]);
  }
  return U;
}

std::vector<double> imposed_flow(const ProfileResult& r, const ProfileRunInfo& info,
                                 const std::string& table) {
  const std::string& src = info.source;
  if (info.homogeneous)
    throw InputError("balance: " + src +
                     " is a homogeneous run (simple shear): no stress gradient to balance");
  const double ly = r.geometry.ly;
  if (info.flow == "sinusoidal") {
    require(std::isfinite(info.kappa), "kappa", info.kappa, "finite (profile's /@kappa)");
    return sinusoidal_flow(r.y, info.kappa, ly);
  }
  if (info.flow != "tabulated")
    throw InputError("balance: " + src + ": flow '" + info.flow +
                     "' is not sinusoidal or tabulated");
  if (table.empty())
    throw InputError("balance: " + src +
                     " has a tabulated flow, which profile files do not store: give --table "
                     "U.csv (columns y, U)");
  const auto t = read_csv(table);
  const int cy = t.column("y"), cu = t.column("U");
  if (cy < 0 || cu < 0) throw InputError(table + ": needs columns y and U");
  std::vector<double> ty, tu;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    ty.push_back(t.number(k, cy));
    tu.push_back(t.number(k, cu));
    if (k > 0 && !(ty[k] > ty[k - 1])) throw InputError(table + ": y must increase strictly");
  }
  return tabulated_flow(r.y, ty, tu, ly);
}

std::string balance_summary(const BalanceResult& b) {
  char buf[320];
  if (std::isfinite(b.ld_derived))
    std::snprintf(buf, sizeof buf,
                  "l_d fitted %.3f +- %.3f (chi2/dof %.2g), derived %.4g (radii); residual/drag "
                  "%.3f at the derived l_d, %.3f at the fitted (noise %.3f)",
                  b.ld_fit, b.ld_fit_err, b.chi2_dof, b.ld_derived, b.rel_residual_derived,
                  b.rel_residual_fit, b.rel_noise);
  else
    std::snprintf(buf, sizeof buf,
                  "l_d fitted %.3f +- %.3f (chi2/dof %.2g), derived unknown (not recorded); "
                  "residual/drag %.3f at the fitted (noise %.3f)",
                  b.ld_fit, b.ld_fit_err, b.chi2_dof, b.rel_residual_fit, b.rel_noise);
  return buf;
}

}  // namespace densus::analysis
