"""F1a, mu/J = eta_0 (phi_J - phi)^-nu, refitted at one fixed nu for the H and IH points.

`densus-analyze collapse` fits eta_0, nu and phi_J of the homogeneous (F1a_H) and the
inhomogeneous (F1a_IH) points separately. With nu free in both, ln eta_0 is strongly
correlated with nu, and eta_0^IH/eta_0^H compares prefactors of different power laws. The
paper's ratio (about 2-3) is between curves of the same exponent (nu ~ 2), so the report also
gives it at nu fixed, from the points the collapse used (its /points group; IH points below
its phi_J^H as in F1a_IH, or all of them). Same weighting as collapse: y = ln(mu/J), sigma_y from the relative
errors of mu and J; errors scaled by sqrt(chi2/dof) where that exceeds 1.
"""
import math

import numpy as np
from scipy.optimize import minimize_scalar


def fit_fixed_nu(phi, y, sy, nu):
    """Least squares of y = c - nu ln(phi_J - phi) over c and phi_J > max(phi).

    Returns dict(c, c_err, phi_J, phi_J_err, chi2, dof, phi_max, at_edge) or None for fewer
    than 3 points; at_edge: phi_J within 1e-3 of max(phi) or at the far bound (not resolved).
    """
    phi, y, sy = (np.asarray(a, float) for a in (phi, y, sy))
    keep = np.isfinite(phi) & np.isfinite(y) & np.isfinite(sy) & (sy > 0)
    phi, y, sy = phi[keep], y[keep], sy[keep]
    if len(phi) < 3:
        return None
    w = 1 / sy**2
    xm = phi.max()

    def best_c(pj):
        return np.sum(w * (y + nu * np.log(pj - phi))) / np.sum(w)

    def chi2(c, pj):
        return float(np.sum(w * (y - c + nu * np.log(pj - phi)) ** 2))

    # phi_J = xm + exp(t): the distance to the densest point, on a log scale (1e-5 .. 0.5)
    res = minimize_scalar(lambda t: chi2(best_c(xm + math.exp(t)), xm + math.exp(t)),
                          bounds=(math.log(1e-5), math.log(0.5)), method="bounded",
                          options={"xatol": 1e-10})
    pj = xm + math.exp(res.x)
    c = best_c(pj)
    dof = len(phi) - 2
    # curvature of chi2 in (c, phi_J): covariance = 2 H^-1 (central differences)
    hc, hp = 1e-4, 1e-4 * (pj - xm)
    f = lambda dc, dp: chi2(c + dc, pj + dp)  # noqa: E731
    f0 = f(0, 0)
    h11 = (f(hc, 0) - 2 * f0 + f(-hc, 0)) / hc**2
    h22 = (f(0, hp) - 2 * f0 + f(0, -hp)) / hp**2
    h12 = (f(hc, hp) - f(hc, -hp) - f(-hc, hp) + f(-hc, -hp)) / (4 * hc * hp)
    try:
        cov = 2 * np.linalg.inv(np.array([[h11, h12], [h12, h22]]))
    except np.linalg.LinAlgError:
        cov = np.full((2, 2), np.nan)
    scale = max(1.0, f0 / dof) if dof > 0 else float("nan")
    err = np.sqrt(np.abs(np.diag(cov)) * scale)
    # a jamming point on (within 1e-3 of) the densest point or at the far bound is set by the
    # parametrisation, not by the data: its curvature error means nothing
    at_edge = bool(pj - xm < 1e-3 or res.x > math.log(0.5) - 1e-3)
    return dict(c=c, c_err=float(err[0]), phi_J=pj, phi_J_err=float(err[1]), chi2=f0, dof=dof,
                phi_max=float(xm), at_edge=at_edge)


def ratio_fixed_nu(collapse_h5, nu=2.0, all_ih=False):
    """eta_0^IH/eta_0^H at fixed nu from a collapse file; None where either fit is impossible.

    IH points: those below the collapse's phi_J^H (as its F1a_IH), or with `all_ih` every IH
    point (the paper's claim is that IH flow goes on past phi_J^H towards phi_RCP).
    Returns dict(nu, ratio, ratio_err, H=fit, IH=fit, n_H, n_IH).
    """
    import h5py
    with h5py.File(collapse_h5, "r") as f:
        if "points" not in f:
            return None
        p = {k: f["points"][k][()] for k in ("phi", "J", "J_err", "mu", "mu_err", "homogeneous")}
        phi_JH = float(f.attrs.get("phi_JH", float("nan")))
    h = p["homogeneous"].astype(bool)
    mu = np.abs(p["mu"])
    with np.errstate(divide="ignore", invalid="ignore"):
        y = np.log(mu / p["J"])
        sy = np.hypot(p["mu_err"] / mu, p["J_err"] / p["J"])
    ih = ~h & (p["phi"] < phi_JH) if math.isfinite(phi_JH) and not all_ih else ~h
    fh = fit_fixed_nu(p["phi"][h], y[h], sy[h], nu)
    fi = fit_fixed_nu(p["phi"][ih], y[ih], sy[ih], nu)
    if not fh or not fi:
        return None
    r = math.exp(fi["c"] - fh["c"])
    return dict(nu=nu, ratio=r, ratio_err=r * math.hypot(fi["c_err"], fh["c_err"]), H=fh, IH=fi,
                n_H=int(h.sum()), n_IH=int(ih.sum()))
