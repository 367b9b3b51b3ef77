"""The walls' effect on the local rheology: mu(J) and phi(J) of the bins of wall-bounded runs,
near-wall against interior, next to the periodic study's points and its calibrated closure.

Each profile file's bins are classed by /profiles/wall_region (0 = the gap's interior, 1 =
within one large diameter, 2.8 a, of a wall plane, 2 = inside a wall layer, left out), the
near-wall ones split by the distance d of the bin's centre from the nearer wall plane: the
first layer (d < 1 a, the spheres touching the wall) and the next (1 a <= d < 2.8 a). Bins
whose J is not above its own error (the channel's plug) are left out: ln J is noise there. For each kept bin the deviation from the
closure at the bin's J is computed: d ln mu = ln(mu / mu_closure(J)) and d phi = phi -
phi_closure(J), the closure taken as the parametric curve (J(phi), mu(phi)) of `predict
--closure-table`. The same deviations of the periodic study's inhomogeneous bins (the
points the closure was calibrated on) give the floor any bin of a periodic run shows.

usage: /usr/bin/python3 wall_rheology.py --closure CLOSURE.csv --points POINTS.csv
           --out PREFIX PROFILE.h5 [PROFILE2.h5 ...]
  prints a table (markdown); writes PREFIX.csv (every kept bin) and PREFIX.png
"""
import argparse
import csv
import os

import h5py
import numpy as np


def closure_curves(path):
    rows = list(csv.DictReader(open(path)))
    phi = np.array([float(r["phi"]) for r in rows])
    J = np.array([float(r["J"]) for r in rows])
    mu = np.array([float(r["mu"]) for r in rows])
    ok = (J > 0) & np.isfinite(J) & np.isfinite(mu) & (mu > 0)
    phi, J, mu = phi[ok], J[ok], mu[ok]
    order = np.argsort(J)  # interpolation in ln J needs J ascending
    return phi[order], np.log(J[order]), np.log(mu[order])


def deviations(phi, J, mu, curve):
    cphi, clnJ, clnmu = curve
    lnJ = np.log(J)
    inside = (lnJ >= clnJ[0]) & (lnJ <= clnJ[-1])
    dmu = np.where(inside, np.log(mu) - np.interp(lnJ, clnJ, clnmu), np.nan)
    dphi = np.where(inside, phi - np.interp(lnJ, clnJ, cphi), np.nan)
    return dmu, dphi


CLASSES = ("interior", "next layers (1-2.8 a)", "first layer (< 1 a)")


def wall_bins(path, phi_name):
    with h5py.File(path, "r") as f:
        g = f["profiles"]
        region = g["wall_region"][...]
        cols = {k: g[k][...] for k in ("y", "J", "J_err", "mu", "Theta_s")}
        cols["phi"] = g[phi_name][...]
        avg = "averaged_from" in f.attrs
        run = f.attrs["averaged_from"][0] if avg else f.attrs["source"]
        run = run.decode() if isinstance(run, bytes) else str(run)
    with h5py.File(run, "r") as f:
        y0, y1 = float(f["parameters"].attrs["y_bottom"]), float(f["parameters"].attrs["y_top"])
    keep = (region < 2) & (cols["J"] > cols["J_err"]) & (cols["J"] > 0)
    n_dropped = int(((region < 2) & ~keep).sum())
    out = {k: v[keep] for k, v in cols.items()}
    out["mu"] = np.abs(out["mu"])
    d = np.minimum(out["y"] - y0, y1 - out["y"])
    out["cls"] = np.where(region[keep] == 0, 0, np.where(d < 1, 2, 1))
    name = os.path.splitext(os.path.basename(path))[0].replace("_prof", "")
    return out, n_dropped, name


def periodic_points(path):
    rows = list(csv.DictReader(open(path)))
    pick = lambda kind: np.array([[float(r["phi"]), float(r["J"]), float(r["mu"])]
                                  for r in rows if r["kind"] == kind and float(r["J"]) > 0])
    return pick("H"), pick("IH")


def stats(d):
    d = d[np.isfinite(d)]
    if len(d) == 0:
        return "n/a"
    return f"{np.mean(d):+.3f} ({np.sqrt(np.mean(d ** 2)):.3f})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("profiles", nargs="+")
    ap.add_argument("--closure", required=True, help="CSV of predict --closure-table")
    ap.add_argument("--points", required=True, help="the periodic study's state points (CSV)")
    ap.add_argument("--phi", default="phi_overlap", choices=["phi_overlap", "phi"])
    ap.add_argument("--out", required=True, help="prefix of the CSV and PNG")
    a = ap.parse_args()
    curve = closure_curves(a.closure)
    H, IH = periodic_points(a.points)
    ih_dmu, ih_dphi = deviations(IH[:, 0], IH[:, 1], IH[:, 2], curve)
    print("| bins | n | d ln mu at given J: mean (RMS) | d phi at given J: mean (RMS) |")
    print("|---|---|---|---|")
    print(f"| periodic study, inhomogeneous bins (the calibration's) | {len(IH)} | "
          f"{stats(ih_dmu)} | {stats(ih_dphi)} |")
    runs = []
    with open(a.out + ".csv", "w") as f:
        f.write("run,y,layer,phi,J,mu,Theta_s,dlnmu,dphi\n")
        for path in a.profiles:
            b, dropped, name = wall_bins(path, a.phi)
            dmu, dphi = deviations(b["phi"], b["J"], b["mu"], curve)
            runs.append((name, b))
            for k, cls in enumerate(CLASSES):
                sel = b["cls"] == k
                print(f"| {name}, {cls} | {int(sel.sum())} | {stats(dmu[sel])} | "
                      f"{stats(dphi[sel])} |")
            if dropped:
                print(f"| {name}: bins left out (J not above its error) | {dropped} | | |")
            for k in range(len(b["y"])):
                f.write(f"{name},{b['y'][k]:.4g},{int(b['cls'][k])},{b['phi'][k]:.6g},"
                        f"{b['J'][k]:.6g},{b['mu'][k]:.6g},{b['Theta_s'][k]:.6g},"
                        f"{dmu[k]:.6g},{dphi[k]:.6g}\n")
    plot(runs, H, IH, curve, a.out + ".png")


def plot(runs, H, IH, curve, file):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (am, ap_) = plt.subplots(1, 2, figsize=(10, 4.2))
    cphi, clnJ, clnmu = curve
    for ax, col, cy in ((am, 2, np.exp(clnmu)), (ap_, 0, cphi)):
        ax.plot(IH[:, 1], IH[:, col], ".", color="0.75", ms=3, label="periodic IH bins")
        ax.plot(H[:, 1], H[:, col], "s", color="0.35", ms=4, label="periodic homogeneous")
        ax.plot(np.exp(clnJ), cy, "k-", lw=1.2, label="calibrated closure")
        ax.set_xscale("log")
        ax.set_xlabel("J")
    markers = ["o", "^", "D", "v", "s", "P"]
    for k, (name, b) in enumerate(runs):
        m = markers[k % len(markers)]
        for cls, colr in zip(range(3), ("tab:blue", "tab:orange", "tab:red")):
            sel, lab = b["cls"] == cls, CLASSES[cls]
            am.plot(b["J"][sel], b["mu"][sel], m, mfc="none", color=colr, ms=5,
                    label=f"{name} {lab}")
            ap_.plot(b["J"][sel], b["phi"][sel], m, mfc="none", color=colr, ms=5)
    # the data's J range (the closure plunges towards J = 0 at its jamming point)
    Jall = np.concatenate([IH[:, 1], H[:, 1]] + [b["J"] for _, b in runs])
    for ax in (am, ap_):
        ax.set_xlim(Jall.min() / 2, Jall.max() * 2)
    am.set_ylim(0.05, 4)
    am.set_yscale("log")
    am.set_ylabel("mu")
    ap_.set_ylabel("phi (slab overlap)")
    am.legend(fontsize=6, loc="lower right")
    fig.tight_layout()
    fig.savefig(file, dpi=130)


if __name__ == "__main__":
    main()
