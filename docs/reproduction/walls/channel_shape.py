"""Shape of the steady channel profiles (docs/reproduction/walls/README.md): what the classic
experiments report, measured on the profile files of `densus-analyze profiles`.

Per profile (bins of the whole box, the gap between the run's wall planes y_bottom, y_top;
s = (y - y_bottom)/H):
- phi at the centre line (the bins within 1.5 a of it) and the mean phi of the two fifths of
  the gap next to the walls beyond the near-wall layer (2.8 a), as migration_time.py;
- the plug: the central region where the measured shear rate is below half the imposed one,
  |du_x/dy| < |dU/dy| / 2, its width (edges interpolated linearly in the ratio) in a and in H;
- the velocity lag at the centre, (U_max - u_centre)/U_max, and the slip at the walls: u of
  the first bin inside each wall plane minus U there, over U_max;
- the bluntness u_centre/<u>, <u> the mean over the gap's bins (1.5 for the Newtonian
  parabola, 1 for a plug flow).

usage: /usr/bin/python3 channel_shape.py PROFILE.h5 [...] [--plot FILE.png]
"""
import argparse
import os

import h5py
import numpy as np

NEAR_WALL = 2.8


def shape(path):
    with h5py.File(path, "r") as f:
        # the run's parameters: its source, or the first run of a seed average
        source = f.attrs["averaged_from"][0] if "averaged_from" in f.attrs else f.attrs["source"]
        source = source.decode() if isinstance(source, bytes) else str(source)
        g = f["profiles"]
        y, phi, ux, gd = (g[k][...] for k in ("y", "phi_overlap", "ux", "gammadot"))
    with h5py.File(source, "r") as f:
        p = f["parameters"].attrs
        y0, y1, umax = float(p["y_bottom"]), float(p["y_top"]), float(p["u_max"])
    H = y1 - y0
    yc = 0.5 * (y0 + y1)
    gap = (y > y0) & (y < y1)
    s = (y - y0) / H
    U = 4 * umax * s * (1 - s)
    dU = 4 * umax * (1 - 2 * s) / H
    centre = np.abs(y - yc) < 1.5
    walls = ((y >= y0 + NEAR_WALL) & (y < y0 + NEAR_WALL + 0.2 * H)) | \
            ((y > y1 - NEAR_WALL - 0.2 * H) & (y <= y1 - NEAR_WALL))
    # plug edges: from the centre outwards, the first bin where |gd| >= |dU|/2 on each side
    ratio = np.where(np.abs(dU) > 0, np.abs(gd) / np.abs(dU), 0.0)
    edges = []
    for side in (-1, 1):
        idx = [k for k in np.argsort(side * (y - yc)) if side * (y[k] - yc) > 0 and gap[k]]
        prev = None
        for k in idx:
            if ratio[k] >= 0.5:
                if prev is None:
                    edges.append(yc)
                else:
                    t = (0.5 - ratio[prev]) / (ratio[k] - ratio[prev])
                    edges.append(y[prev] + t * (y[k] - y[prev]))
                break
            prev = k
        else:
            edges.append(y1 if side > 0 else y0)
    width = abs(edges[1] - edges[0])
    uc = np.interp(yc, y, ux)
    first = [k for k in range(len(y)) if y[k] > y0][0]
    last = [k for k in range(len(y)) if y[k] < y1][-1]
    slip = 0.5 * ((ux[first] - U[first]) + (ux[last] - U[last])) / umax
    return dict(profile=os.path.splitext(os.path.basename(path))[0], gap=H,
                phi_centre=phi[centre].mean(), phi_walls=phi[walls].mean(),
                phi_max=phi[gap & (np.abs(y - yc) < 0.2 * H)].max(),
                plug_a=width, plug_H=width / H, lag=(umax - uc) / umax, slip=slip,
                blunt=uc / ux[gap].mean(), s=s[gap], phi=phi[gap], u=ux[gap] / umax)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("profiles", nargs="+")
    ap.add_argument("--plot")
    a = ap.parse_args()
    rows = [shape(p) for p in a.profiles]
    print("| profile | gap H | phi centre line | phi max (middle 0.4 H) | phi by the walls | "
          "plug width (a, H) | lag at the centre | slip at the walls | u_c / <u> |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['profile']} | {r['gap']:.0f} | {r['phi_centre']:.3f} | {r['phi_max']:.3f} | "
              f"{r['phi_walls']:.3f} | {r['plug_a']:.1f}, {r['plug_H']:.2f} | "
              f"{100 * r['lag']:.1f} % | {100 * r['slip']:+.1f} % | {r['blunt']:.3f} |")
    if a.plot:
        plot(rows, a.plot)


def plot(rows, file):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ap_, au) = plt.subplots(1, 2, figsize=(10, 4))
    for r in rows:
        ap_.plot(r["s"], r["phi"], ".-", lw=0.8, ms=3, label=f"{r['profile']} (H = {r['gap']:.0f} a)")
        au.plot(r["s"], r["u"], ".-", lw=0.8, ms=3)
    s = np.linspace(0, 1, 101)
    au.plot(s, 4 * s * (1 - s), "k--", lw=1, label="U(y), the imposed parabola")
    ap_.set_xlabel("(y - y_bottom) / H")
    au.set_xlabel("(y - y_bottom) / H")
    ap_.set_ylabel("phi (slab overlap, bins of a)")
    au.set_ylabel("u_x / U_max")
    ap_.legend(fontsize=7)
    au.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(file, dpi=130)


if __name__ == "__main__":
    main()
