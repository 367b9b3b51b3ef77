#!/usr/bin/env python3
"""Tables and figure of the pressure-imposed study from its run files (run_study.py):

    /usr/bin/python3 docs/reproduction/pressure/analyze.py --runs /work/studies/pressure

writes, next to this script: equivalence.csv (volume- against pressure-imposed, two state
points, two seeds each), jseries.csv (the J series, both frictions), fit_phiJ.csv (phi_J^H from
`densus-analyze fit` on the J series and on the small study's volume-imposed series) and
jseries.png (mu(J) and phi(J) with the volume-imposed points).

Averages are over the steady window (strain >= 3 volume-imposed, >= 4 pressure-imposed, the
loop's transient included in the rest); errors are block averages (8 blocks) of the
observables; seeds are combined as the mean with the errors added in quadrature / 2.
"""
import argparse
import csv
import glob
import os
import re
import subprocess

import h5py
import numpy as np

from run_study import done  # a finished run (a running one is open for writing)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
ANALYZE = os.path.join(ROOT, "build", "analysis", "densus-analyze")
SMALL_STUDY = os.path.join(ROOT, "docs", "reproduction", "state_points.csv")
BLOCKS = 8


def block(x):
    x = np.asarray(x)
    n = len(x) // BLOCKS
    means = x[: n * BLOCKS].reshape(BLOCKS, n).mean(axis=1)
    return float(np.mean(x)), float(np.std(means, ddof=1) / np.sqrt(BLOCKS))


def runs_matching(runs, pattern):
    return [p for p in sorted(glob.glob(os.path.join(runs, pattern))) if done(p)]


def observables(path, start):
    with h5py.File(path, "r") as f:
        o = f["observables"]
        prm = dict(f["parameters"].attrs)
        g = o["strain/value"][...]
        w = g >= start
        rate = float(prm["shear_rate"])
        P = o["pressure/value"][w]
        syy = -o["stress/value"][w, 1, 1]
        if "volume_fraction" in o:
            phi = block(o["volume_fraction/value"][w])
        else:
            phi = (float(prm["phi"]), 0.0)
        out = dict(phi=phi, P=block(P), syy=block(syy), mu=block(o["mu/value"][w]),
                   Z=block(o["contact_number/value"][w]))
        # J of the window: eta gammadot / mean P (the ratio of means, as the analysis takes it)
        out["J"] = (rate / out["P"][0], rate * out["P"][1] / out["P"][0] ** 2)
        out["strain"] = float(g[-1])
        return out, prm


def combine(items):
    vals = np.array([v for v, _ in items])
    errs = np.array([e for _, e in items])
    return float(vals.mean()), float(np.sqrt(np.sum(errs ** 2)) / len(items))


def equivalence(runs):
    rows = []
    for phi in ("0.550", "0.580"):
        for mode, start in (("V", 3.0), ("P", 4.0)):
            per_seed = []
            for path in runs_matching(runs, f"{mode}_phi{phi}_s*.h5"):
                o, _ = observables(path, start)
                per_seed.append(o)
            if not per_seed:
                continue
            row = dict(state=phi, control="volume" if mode == "V" else "pressure",
                       seeds=len(per_seed))
            for q in ("phi", "syy", "P", "mu", "J", "Z"):
                row[q], row[q + "_err"] = combine([o[q] for o in per_seed])
                for k, o in enumerate(per_seed):
                    row[f"{q}_s{k + 1}"] = o[q][0]
            rows.append(row)
    return rows


def jseries(runs):
    rows = []
    for path in runs_matching(runs, "J_mup*_J*_s*.h5"):
        m = re.search(r"J_mup([0-9.]+)_J([0-9.e-]+)_s(\d+)\.h5$", path)
        o, prm = observables(path, 4.0)
        row = dict(mu_p=float(m.group(1)), J_target=float(m.group(2)), seed=int(m.group(3)),
                   strain=o["strain"], phi_start=float(prm["phi"]))
        for q in ("phi", "P", "mu", "J", "Z"):
            row[q], row[q + "_err"] = o[q]
        rows.append(row)
    return rows


def fit_laws(inputs, label, work, unweighted=False):
    """phi_J^H of phi = phi_J^H - B J^beta and mu_J of mu = mu_J + A J^alpha, fitted by
    `densus-analyze fit` on profile files or a CSV of state points."""
    out = os.path.join(work, "fit_" + label + ("_unweighted" if unweighted else ""))
    subprocess.run([ANALYZE, "fit", *inputs, "-o", out] + (["--unweighted"] if unweighted else []),
                   check=True, capture_output=True)
    res = {}
    with h5py.File(out + ".h5", "r") as f:
        for law, key in (("phi_J", "phi_JH"), ("mu_J", "mu_J")):
            a = f["laws"][law].attrs
            res[key], res[key + "_err"] = float(a["value"][0]), float(a["error"][0])
            res[key + "_chi2_red"] = float(a["chi2_red"])
            res["n_points"] = int(a["n_points"])
    return res


def volume_imposed_csv(mu_p, work):
    """The small study's volume-imposed points of one friction as a CSV for `fit`."""
    path = os.path.join(work, f"volume_mup{mu_p}.csv")
    with open(SMALL_STUDY) as f, open(path, "w", newline="") as fo:
        w = csv.writer(fo)
        w.writerow(["phi", "J", "mu", "Theta_s", "phi_err", "J_err", "mu_err", "Theta_s_err"])
        for r in csv.DictReader(f):
            if r["kind"] == "H" and r["system"] == f"spheres_mup{mu_p}":
                w.writerow([r["phi"], r["J"], r["mu"], r["Theta_s"], "1e-6", r["J_err"],
                            r["mu_err"], r["Theta_s_err"]])
    return path


def profiles(paths, work):
    out = []
    for p in paths:
        prof = os.path.join(work, os.path.basename(p).replace(".h5", "_prof.h5"))
        if not os.path.exists(prof):
            subprocess.run([ANALYZE, "profiles", p, "-o", prof, "--t-start",
                            str(4.0 / 0.01)], check=True, capture_output=True)
        out.append(prof)
    return out


def write_csv(path, rows):
    keys = list(rows[0].keys())
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as fo:
        w = csv.DictWriter(fo, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def small_study_points():
    pts = {}
    with open(SMALL_STUDY) as f:
        for r in csv.DictReader(f):
            if r["kind"] != "H" or not r["system"].startswith("spheres"):
                continue
            mu_p = float(r["system"].split("mup")[1])
            pts.setdefault(mu_p, []).append((float(r["phi"]), float(r["J"]), float(r["J_err"]),
                                             float(r["mu"]), float(r["mu_err"])))
    return pts


def figure(rows, path, fits=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    vol = small_study_points()
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for mu_p, colour in ((0.2, "C0"), (0.5, "C3")):
        r = [x for x in rows if x["mu_p"] == mu_p]
        if r:
            J = np.array([x["J"] for x in r])
            ax[0].errorbar(J, [x["mu"] for x in r], yerr=[x["mu_err"] for x in r], fmt="o",
                           color=colour, ms=4, label=f"pressure-imposed, $\\mu_p$ = {mu_p}")
            ax[1].errorbar(J, [x["phi"] for x in r], yerr=[x["phi_err"] for x in r], fmt="o",
                           color=colour, ms=4)
        v = np.array(vol.get(mu_p, []))
        if len(v):
            ax[0].errorbar(v[:, 1], v[:, 3], xerr=v[:, 2], yerr=v[:, 4], fmt="s", mfc="none",
                           color=colour, ms=5, label=f"volume-imposed, $\\mu_p$ = {mu_p}")
            ax[1].errorbar(v[:, 1], v[:, 0], xerr=v[:, 2], fmt="s", mfc="none", color=colour,
                           ms=5)
    for f in fits:  # the J -> 0 limits of the pressure-imposed fits
        if f["control"] != "pressure" or f["fit"] != "weighted":
            continue
        colour = "C0" if f["mu_p"] == 0.2 else "C3"
        ax[0].axhline(f["mu_J"], color=colour, ls="--", lw=0.8)
        ax[1].axhline(f["phi_JH"], color=colour, ls="--", lw=0.8)
        ax[1].text(1.1e-4, f["phi_JH"] + 0.002, f"$\\phi_J^H$ = {f['phi_JH']:.3f}",
                   color=colour, fontsize=7)
        ax[0].text(1.1e-4, f["mu_J"] + 0.02, f"$\\mu_J$ = {f['mu_J']:.3f}", color=colour,
                   fontsize=7)
    for a in ax:
        a.set_xscale("log")
        a.set_xlim(5e-5, 0.4)
        a.set_xlabel("$J = \\eta\\dot\\gamma/P$")
    ax[0].set_ylabel("$\\mu$")
    ax[1].set_ylabel("$\\phi$")
    ax[0].legend(fontsize=7)
    fig.suptitle("Homogeneous shear, N = 300 spheres, squeeze-only lubrication; dashed: "
                 "J -> 0 limits of the fits to the pressure-imposed points", fontsize=8)
    fig.savefig(path, dpi=150)


def tables(eq, js, fits):
    """The README's tables, in Markdown (tables.md)."""
    out = []
    if eq:
        out += ["| phi (start) | control | phi | -sigma_yy | P | mu | J | Z |",
                "|---|---|---|---|---|---|---|---|"]
        for r in eq:
            f = lambda q, d=4: f"{r[q]:.{d}f} ± {r[q + '_err']:.{d}f}"
            out.append(f"| {r['state']} | {r['control']} | {f('phi')} | {r['syy']:.4g} ± "
                       f"{r['syy_err']:.2g} | {r['P']:.4g} ± {r['P_err']:.2g} | {f('mu', 3)} | "
                       f"{r['J']:.4g} ± {r['J_err']:.2g} | {f('Z', 3)} |")
        out.append("")
        for k in range(0, len(eq) - 1, 2):
            v, p = eq[k], eq[k + 1]
            if v["control"] != "volume" or p["control"] != "pressure":
                continue
            diffs = []
            for q in ("phi", "mu", "J", "Z"):
                d = p[q] - v[q]
                e = (p[q + "_err"] ** 2 + v[q + "_err"] ** 2) ** 0.5
                diffs.append(f"{q} {d:+.3g} ({abs(d) / e:.1f} σ)" if e > 0 else f"{q} {d:+.3g}")
            out.append(f"- phi {v['state']}: pressure − volume: " + ", ".join(diffs))
        out.append("")
    if js:
        out += ["| mu_p | J imposed | seed | shear rate x P | phi | mu | J measured | Z |",
                "|---|---|---|---|---|---|---|---|"]
        for r in js:
            out.append(f"| {r['mu_p']:g} | {r['J_target']:.3g} | {r['seed']} | "
                       f"{r['P'] * r['J']:.3g} x {r['P']:.3g} | {r['phi']:.4f} ± "
                       f"{r['phi_err']:.4f} | {r['mu']:.3f} ± {r['mu_err']:.3f} | "
                       f"{r['J']:.3g} ± {r['J_err']:.1g} | {r['Z']:.2f} |")
        out.append("")
    if fits:
        out += ["| mu_p | points | fit | phi_J^H | chi2_red | mu_J | points |",
                "|---|---|---|---|---|---|---|"]
        for r in fits:
            out.append(f"| {r['mu_p']:g} | {r['control']} | {r['fit']} | {r['phi_JH']:.4f} ± "
                       f"{r['phi_JH_err']:.4f} | {r['phi_JH_chi2_red']:.3g} | {r['mu_J']:.3f} ± "
                       f"{r['mu_J_err']:.3f} | {r['n_points']} |")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", default=HERE)
    a = ap.parse_args()
    work = os.path.join(a.runs, "analysis")
    os.makedirs(work, exist_ok=True)
    eq = equivalence(a.runs)
    if eq:
        write_csv(os.path.join(a.out, "equivalence.csv"), eq)
    js = jseries(a.runs)
    fits = []
    if js:
        write_csv(os.path.join(a.out, "jseries.csv"), js)
        for mu_p in sorted({r["mu_p"] for r in js}):
            files = runs_matching(a.runs, f"J_mup{mu_p}_J*_s*.h5")
            if len(files) < 4:
                continue
            prof = profiles(files, work)
            vol = volume_imposed_csv(mu_p, work)
            jr = [r["J"] for r in js if r["mu_p"] == mu_p]
            for unweighted in (False, True):
                w = "unweighted" if unweighted else "weighted"
                fits.append(dict(mu_p=mu_p, control="pressure", fit=w, J_min=min(jr),
                                 **fit_laws(prof, f"mup{mu_p}", work, unweighted)))
                fits.append(dict(mu_p=mu_p, control="volume", fit=w,
                                 **fit_laws([vol], f"volume_mup{mu_p}", work, unweighted)))
                # the small study's series gaining the pressure-imposed points
                fits.append(dict(mu_p=mu_p, control="volume+pressure", fit=w, J_min=min(jr),
                                 **fit_laws([vol] + prof, f"both_mup{mu_p}", work, unweighted)))
        if fits:
            write_csv(os.path.join(a.out, "fit_phiJ.csv"), fits)
        figure(js, os.path.join(a.out, "jseries.png"), fits)
    with open(os.path.join(a.out, "tables.md"), "w") as fo:
        fo.write(tables(eq, js, fits if js else []))


if __name__ == "__main__":
    main()
