#include "core/levmar.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>

#include "core/error.hpp"

namespace densus::analysis {

void gsl_quiet() {
  static const bool done = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)done;
}

namespace {
int residual_cb(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* prob = static_cast<const LmProblem*>(data);
  std::vector<double> r(prob->n_residuals);
  prob->residuals(gsl_vector_const_ptr(x, 0), r.data());
  for (std::size_t i = 0; i < r.size(); ++i)
    gsl_vector_set(f, i, std::isfinite(r[i]) ? r[i] : 1e10);  // steer away from bad regions
  return GSL_SUCCESS;
}
}  // namespace

LmResult levmar(const LmProblem& prob, bool scale_by_chi2) {
  gsl_quiet();
  const std::size_t np = prob.start.size(), n = prob.n_residuals;
  if (np == 0) throw InputError("levmar: no parameters");
  if (n < np)
    throw InputError("fit needs at least " + std::to_string(np) + " points, got " +
                     std::to_string(n));
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residual_cb;
  fdf.df = nullptr;  // finite differences
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = np;
  fdf.params = const_cast<LmProblem*>(&prob);
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np);
  if (!w) throw InputError("levmar: GSL workspace allocation failed");
  std::vector<double> x0 = prob.start;
  gsl_vector_view xv = gsl_vector_view_array(x0.data(), np);
  LmResult res;
  int status = gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  int info = 0;
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(prob.max_iterations, 1e-10, 1e-10, 1e-12, nullptr, nullptr,
                                         &info, w);
  res.converged = status == GSL_SUCCESS;
  res.message = res.converged ? (info == 1   ? "converged (small step)"
                                 : info == 2 ? "converged (small gradient)"
                                             : "converged")
                              : std::string("not converged: ") + gsl_strerror(status);
  res.iterations = gsl_multifit_nlinear_niter(w);
  const gsl_vector* xs = gsl_multifit_nlinear_position(w);
  res.p.assign(np, 0.0);
  for (std::size_t k = 0; k < np; ++k) res.p[k] = gsl_vector_get(xs, k);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  gsl_blas_ddot(f, f, &res.chi2);
  res.dof = n - np;
  res.chi2_red = res.dof > 0 ? res.chi2 / static_cast<double>(res.dof) : std::nan("");
  gsl_matrix* jac = gsl_multifit_nlinear_jac(w);
  gsl_matrix* cov = gsl_matrix_alloc(np, np);
  gsl_multifit_nlinear_covar(jac, 0.0, cov);
  const double scale = scale_by_chi2 && res.dof > 0 ? res.chi2_red : 1.0;
  res.cov.assign(np * np, 0.0);
  res.err.assign(np, 0.0);
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t j = 0; j < np; ++j) res.cov[i * np + j] = scale * gsl_matrix_get(cov, i, j);
  for (std::size_t i = 0; i < np; ++i) res.err[i] = std::sqrt(std::max(res.cov[i * np + i], 0.0));
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return res;
}

}  // namespace densus::analysis
