"""The x-momentum budget across the gap of plane Couette runs (docs/reproduction/walls/README.md):
where the shear stress goes between the walls and the centre plane.

Per profile file (bins of a across the box; the run file from its source): the drag per
volume on the suspension, f_b = (9 eta phi_b / (2 a^2 l_d)) (U_b - u_b), phi by centre (the
particles whose drag the bin holds), U the imposed Couette flow (the nearer wall's velocity
outside the gap), l_d the profile's drag length; and the shear stress that the balance
d sigma_xy/dy = -f carries from the bottom wall, sigma_mom(y) = tau_bottom - sum of f dy
below y, tau_bottom the run's measured wall shear stress over the profile's window. Printed:
the walls' stresses, the drag of each half of the gap and of the near-wall layers (within
2.8 a of a wall plane, the wall layers included), sigma_mom at the centre plane against the
centre-binned sigma_xy of the gap's interior, and the interior shear rate against the imposed.

usage: /usr/bin/python3 couette_budget.py PROFILE.h5 [...] [--plot FILE.png]
"""
import argparse
import os

import h5py
import numpy as np

NEAR_WALL = 2.8


def budget(path):
    with h5py.File(path, "r") as f:
        g = f["profiles"]
        y, u, phi, region = (g[k][...] for k in ("y", "ux", "phi", "wall_region"))
        sxy = g["sigma"][:, 0, 1]
        ld, t0, t1 = (float(f.attrs[k]) for k in ("drag_length", "t_start", "t_end"))
        run = f.attrs["source"]
        run = run.decode() if isinstance(run, bytes) else str(run)
    with h5py.File(run, "r") as r:
        p = r["parameters"].attrs
        y0, y1, V = float(p["y_bottom"]), float(p["y_top"]), float(p["wall_speed"])
        ob = r["observables"]
        t = ob["wall_stress_bottom/time"][...]
        sel = (t >= t0) & (t <= t1)
        tau_b = ob["wall_stress_bottom/value"][sel, 0].mean()
        tau_t = ob["wall_stress_top/value"][sel, 0].mean()
    w = y[1] - y[0]
    U = np.clip(-V + 2 * V * (y - y0) / (y1 - y0), -V, V)
    f = np.nan_to_num(9 * phi / (2 * ld) * (U - u))  # eta = a = 1
    sigma_mom = tau_b - np.cumsum(f) * w + 0.5 * f * w  # at the bin centres
    mid = len(y) // 2
    near = (y - y0 < NEAR_WALL) | (y1 - y < NEAR_WALL)
    interior = region == 0
    slope = np.polyfit(y[interior], u[interior], 1)[0]
    return dict(name=os.path.splitext(os.path.basename(path))[0].replace("_prof", ""),
                tau_b=tau_b, tau_t=tau_t, drag_bottom=f[:mid].sum() * w,
                drag_top=f[mid:].sum() * w, drag_near=f[near & (y < 0.5 * (y0 + y1))].sum() * w,
                sigma_centre=np.interp(0.5 * (y0 + y1), y, sigma_mom),
                sxy_interior=sxy[interior].mean(), rate=slope, rate_imposed=2 * V / (y1 - y0),
                y=y, sigma_mom=sigma_mom, sxy=sxy, y0=y0, y1=y1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("profiles", nargs="+")
    ap.add_argument("--plot")
    a = ap.parse_args()
    rows = [budget(p) for p in a.profiles]
    print("| run | tau bottom, top | drag in the bottom half (of it within 2.8 a of the wall) "
          "| drag in the top half | sigma at the centre from the budget | interior "
          "sigma_xy (centre binning) | interior shear rate / imposed |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r['tau_b']:+.4f}, {r['tau_t']:+.4f} | {r['drag_bottom']:+.4f} "
              f"({r['drag_near']:+.4f}) | {r['drag_top']:+.4f} | {r['sigma_centre']:.4f} | "
              f"{r['sxy_interior']:.4f} | {r['rate'] / r['rate_imposed']:.4f} |")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4))
        for r in rows:
            gap = (r["y"] > r["y0"] - 2) & (r["y"] < r["y1"] + 2)
            line, = ax.plot(r["y"][gap], r["sigma_mom"][gap], "-", label=f"{r['name']}: "
                            "wall stress + drag (momentum budget)")
            ax.plot(r["y"][gap], r["sxy"][gap], ".", color=line.get_color(), ms=4,
                    label=f"{r['name']}: centre-binned sigma_xy")
        for yw in (rows[0]["y0"], rows[0]["y1"]):
            ax.axvline(yw, color="0.6", lw=0.6, ls="--")
        ax.set_xlabel("y / a")
        ax.set_ylabel("sigma_xy")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=130)


if __name__ == "__main__":
    main()
