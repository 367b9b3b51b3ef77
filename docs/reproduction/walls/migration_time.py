"""Migration time of wall-bounded runs (channel or Couette, docs/walls.md).

Per sample of the run's in-run profile sums (/observables/profile_sums, every 0.01 strain by
default; the snapshots when the run has no sums), the slab-overlap volume fraction of three
regions of the gap: the centre (the middle fifth) and the two fifths next to the walls,
beyond the near-wall layer of one large diameter (2.8 a) that the walls' structure orders.
Delta = phi_centre - phi_walls is fitted by

    Delta(gamma) = Delta_inf + (Delta_0 - Delta_inf) exp(-gamma / gamma_m),

gamma the strain of the run (`--strain` counts the wall shear rate x time). Delta_0 is free:
a packing of a few hundred particles per region starts with a contrast of its own. The fit's
errors come from a moving-block bootstrap of the residuals (blocks of 2 strain units, longer
than the correlation time of the fluctuations), not from the least-squares covariance, which
treats the 100 samples per strain unit as independent.

Model-free companions: gamma_50 and gamma_90, the first strains at which the running mean of
Delta over one strain unit has covered 50 % and 90 % of the way from Delta_0 to Delta_inf.

The time scale against the half-width h = H/2 of the gap: gamma_m / (h/a)^2, and the
effective migration diffusivity D_eff = h^2 / (pi^2 t_m) of the slowest mode of a diffusion
across the half-width (no flux at the wall and at the centre line), in units of
a^2 x the wall shear rate: (h/a)^2 / (pi^2 gamma_m).

usage: /usr/bin/python3 migration_time.py RUN.h5 [RUN2.h5 ...] [--out DIR] [--plot FILE.png]
  prints one line per run; writes DIR/<run>_migration.csv (block means over 0.1 strain) and
  DIR/migration_fits.csv (one row per run)
"""
import argparse
import os

import h5py
import numpy as np
from scipy.optimize import curve_fit

NEAR_WALL = 2.8  # one large diameter: the layers the wall orders (docs/walls.md)


def regions(y0, y1):
    h = y1 - y0
    yc = 0.5 * (y0 + y1)
    return {"centre": [(yc - 0.1 * h, yc + 0.1 * h)],
            "walls": [(y0 + NEAR_WALL, y0 + NEAR_WALL + 0.2 * h),
                      (y1 - NEAR_WALL - 0.2 * h, y1 - NEAR_WALL)]}


def series_from_sums(f, reg):
    """Strain and the regions' phi per sample, from the in-run sums (bins of the whole box)."""
    g = f["observables/profile_sums"]
    cols = [c.decode() if isinstance(c, bytes) else c for c in g.attrs["bin_columns"]]
    k = cols.index("phi_overlap")
    width = float(g.attrs["bin_width"])
    t = g["spheres/bins/time"][...]
    phi = g["spheres/bins/value"][:, :, k]  # [T, nbins]
    centres = (np.arange(phi.shape[1]) + 0.5) * width
    out = {}
    for name, spans in reg.items():
        sel = np.zeros(phi.shape[1], bool)
        for lo, hi in spans:
            sel |= (centres >= lo) & (centres < hi)
        if not sel.any():
            raise SystemExit(f"no bin centre inside the {name} region {spans}")
        out[name] = phi[:, sel].mean(axis=1)
    return t, out


def series_from_snapshots(f, reg):
    """The same by particle centre from the snapshots (runs without in-run sums)."""
    free = f["particles/all/wall"][...] == 0
    vol = 4.0 / 3.0 * np.pi * f["particles/all/radius"][...] ** 3
    pos = f["particles/all/position"]
    t = pos["time"][...]
    area = float(f["parameters"].attrs["Lx"]) * float(f["parameters"].attrs["Lz"])
    out = {name: np.empty(len(t)) for name in reg}
    for s in range(len(t)):
        y = pos["value"][s][:, 1]
        for name, spans in reg.items():
            v = sum(vol[free & (y >= lo) & (y < hi)].sum() for lo, hi in spans)
            out[name][s] = v / (area * sum(hi - lo for lo, hi in spans))
    return t, out


def relaxation(g, d0, dinf, gm):
    return dinf + (d0 - dinf) * np.exp(-g / gm)


def fit(gamma, delta, rng, block_strain=2.0, replicas=200):
    p0 = (delta[0], delta[-len(delta) // 4:].mean(), 2.0)
    bounds = ([-1, -1, 1e-3], [1, 1, 1e4])
    p, _ = curve_fit(relaxation, gamma, delta, p0=p0, bounds=bounds)
    resid = delta - relaxation(gamma, *p)
    step = np.median(np.diff(gamma))
    block = max(1, int(round(block_strain / step)))
    n = len(gamma)
    starts_max = max(1, n - block)
    draws = []
    for _ in range(replicas):
        idx = np.concatenate([np.arange(s, s + block)
                              for s in rng.integers(0, starts_max, n // block + 1)])[:n]
        try:
            q, _ = curve_fit(relaxation, gamma, relaxation(gamma, *p) + resid[idx], p0=p,
                             bounds=bounds)
            draws.append(q)
        except RuntimeError:
            pass
    err = np.std(np.array(draws), axis=0) if draws else np.full(3, np.nan)
    return p, err, len(draws), replicas


def crossing(gamma, delta, d0, dinf, frac, window=1.0):
    """First strain where the running mean over `window` strain has covered `frac` of the way
    from d0 to dinf (NaN if never)."""
    step = np.median(np.diff(gamma))
    k = max(1, int(round(window / step)))
    run = np.convolve(delta, np.ones(k) / k, mode="valid")
    g = gamma[k // 2: k // 2 + len(run)]
    target = d0 + frac * (dinf - d0)
    hit = np.nonzero((run - target) * np.sign(dinf - d0) >= 0)[0]
    return g[hit[0]] if len(hit) else np.nan


def block_means(gamma, cols, width=0.1):
    edges = np.arange(0, gamma[-1] + width, width)
    which = np.digitize(gamma, edges)
    rows = []
    for b in np.unique(which):
        sel = which == b
        rows.append([gamma[sel].mean()] + [c[sel].mean() for c in cols])
    return np.array(rows)


def analyse(path, out_dir, rng):
    with h5py.File(path, "r") as f:
        p = f["parameters"].attrs
        y0, y1 = float(p["y_bottom"]), float(p["y_top"])
        rate = float(p["max_shear_rate"])
        flow = p["walls"].decode() if isinstance(p["walls"], bytes) else str(p["walls"])
        reg = regions(y0, y1)
        if "profile_sums" in f["observables"]:
            t, phi = series_from_sums(f, reg)
            source = "in-run sums, phi by slab overlap"
        else:
            t, phi = series_from_snapshots(f, reg)
            source = "snapshots, phi by centre"
    gamma = t * rate
    delta = phi["centre"] - phi["walls"]
    (d0, dinf, gm), err, n_ok, n_rep = fit(gamma, delta, rng)
    h = 0.5 * (y1 - y0)
    name = os.path.splitext(os.path.basename(path))[0]
    rows = block_means(gamma, [phi["centre"], phi["walls"], delta])
    np.savetxt(os.path.join(out_dir, f"{name}_migration.csv"), rows, delimiter=",",
               header="strain,phi_centre,phi_walls,delta", comments="", fmt="%.6g")
    tail = gamma >= gamma[-1] - 0.5 * (gamma[-1] - gamma[0])
    res = dict(run=name, flow=flow, gap=2 * h, strain=gamma[-1], source=source,
               delta_0=d0, delta_inf=dinf, delta_inf_err=err[1], gamma_m=gm, gamma_m_err=err[2],
               gamma_50=crossing(gamma, delta, d0, dinf, 0.5),
               gamma_90=crossing(gamma, delta, d0, dinf, 0.9), gamma_m_per_h2=gm / h ** 2,
               D_eff=h ** 2 / (np.pi ** 2 * gm), phi_centre_late=phi["centre"][tail].mean(),
               phi_walls_late=phi["walls"][tail].mean(), bootstrap_ok=f"{n_ok}/{n_rep}")
    print(f"{name} ({flow}, gap {2 * h:.1f}, to strain {gamma[-1]:.1f}; {source}): "
          f"Delta_0 {d0:.3f}, Delta_inf {dinf:.3f} +- {err[1]:.3f}, gamma_m {gm:.2f} +- "
          f"{err[2]:.2f}; gamma_50 {res['gamma_50']:.1f}, gamma_90 {res['gamma_90']:.1f}; "
          f"gamma_m/(h/a)^2 = "
          f"{gm / h ** 2:.4f}, D_eff = {h ** 2 / (np.pi ** 2 * gm):.1f} a^2 x wall rate; "
          f"second half: phi centre {res['phi_centre_late']:.3f}, walls "
          f"{res['phi_walls_late']:.3f}")
    return res, gamma, delta


def plot(results, file):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for res, gamma, delta in results:
        rows = block_means(gamma, [delta], width=0.25)
        line, = ax.plot(rows[:, 0], rows[:, 1], lw=0.8, label=f"{res['run']} (H = {res['gap']:.0f} a)")
        ax.plot(gamma, relaxation(gamma, res["delta_0"], res["delta_inf"], res["gamma_m"]),
                color=line.get_color(), lw=1.6, ls="--")
    ax.set_xlabel("strain (wall shear rate x time)")
    ax.set_ylabel("phi centre - phi walls")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.legend(fontsize=7)
    ax.set_title("centre-minus-wall phi (means over 0.25 strain) and fits (dashed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(file, dpi=130)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--plot", help="figure of Delta(strain) with the fits (PNG)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the bootstrap")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = np.random.default_rng(a.seed)
    results = [analyse(p, a.out, rng) for p in a.runs]
    keys = list(results[0][0].keys())
    with open(os.path.join(a.out, "migration_fits.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for res, _, _ in results:
            f.write(",".join(f"{res[k]:.6g}" if isinstance(res[k], float) else str(res[k])
                             for k in keys) + "\n")
    if a.plot:
        plot(results, a.plot)


if __name__ == "__main__":
    main()
