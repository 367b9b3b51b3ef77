#!/usr/bin/python3
"""The x-momentum balance between the walls of a plane Couette run (couette_walls.py, or a
native `kolmogorov.py --walls couette` run): the wall stresses the run file records against
the shear stress of its profile (`densus-analyze profiles`).

In a steady state the suspension between the walls obeys d(sigma_xy - K_xy)/dy = -f, where
sigma_xy is the pair stress (the profile's), K_xy = sum m (v_x - u_x(y)) v_y / V the kinetic
momentum flux and f the drag per volume (sum 6 pi eta a (U - v_x) / V). From the bottom wall,
whose stress tau_bottom = sigma_xy(y_bottom):

    sigma_xy(y) - K_xy(y) = tau_bottom - int_{y_bottom}^{y} f dy'

and at the top wall tau_top = -sigma_xy(y_top), so tau_bottom + tau_top = int f (the drag per
wall area). Across the gap nothing acts along y but the walls: -(sigma_yy - K_yy) is uniform
and equals the normal stress on each wall, -wall_stress_bottom[1] = wall_stress_top[1].
Bins within one large diameter of a wall are left out (the pair stress of a sphere touching a
wall lacks the sphere-wall forces). Errors: standard errors of --blocks block
means over the window t >= --t-start.

    /usr/bin/python3 yade-pkg/examples/couette_balance.py RUN.h5 PROFILES.h5 \
        --t-start T [--csv OUT.csv]
"""
import argparse
import math
import sys

import h5py
import numpy as np


def fail(msg):
    print(f"couette_balance.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def block_mean(x, blocks):
    """Mean and standard error of the block means (x along axis 0)."""
    x = np.asarray(x, float)
    if len(x) < 2 * blocks:
        return x.mean(axis=0), np.full(x.shape[1:], np.nan)
    parts = np.array_split(x, blocks)
    means = np.array([p.mean(axis=0) for p in parts])
    return x.mean(axis=0), means.std(axis=0, ddof=1) / math.sqrt(blocks)


def series(f, name, t0):
    g = f["observables"][name]
    t, v = g["time"][...], g["value"][...]
    return v[t >= t0]


def snapshot_fields(f, edges, y_edges, t0, U):
    """Per snapshot at t >= t0 and per bin (by centre): drag per volume f_x, the kinetic
    fluxes K_xy and K_yy, and the time of each snapshot."""
    p = f["particles/all"]
    t = p["position/time"][...]
    frames = np.nonzero(t >= t0)[0]
    a = p["radius"][...]
    m = p["mass"][...]
    eta = float(f["parameters"].attrs["eta"])
    lx, _, lz = edges
    nb = len(y_edges) - 1
    vol = lx * lz * np.diff(y_edges)
    drag, kin, kin_yy = [], [], []
    for k in frames:
        y = p["position/value"][k][:, 1]
        v = p["velocity/value"][k]
        b = np.clip(np.searchsorted(y_edges, y, side="right") - 1, 0, nb - 1)
        inside = (y >= y_edges[0]) & (y < y_edges[-1])
        fx = 6 * math.pi * eta * a * (U(y) - v[:, 0])
        drag.append(np.bincount(b[inside], fx[inside], nb) / vol)
        mass = np.bincount(b[inside], m[inside], nb)
        ux = np.bincount(b[inside], (m * v[:, 0])[inside], nb) / np.where(mass > 0, mass, 1)
        flux = m * (v[:, 0] - ux[b]) * v[:, 1]
        kin.append(np.bincount(b[inside], flux[inside], nb) / vol)
        uy = np.bincount(b[inside], (m * v[:, 1])[inside], nb) / np.where(mass > 0, mass, 1)
        flux_yy = m * (v[:, 1] - uy[b]) ** 2
        kin_yy.append(np.bincount(b[inside], flux_yy[inside], nb) / vol)
    return np.array(drag), np.array(kin), np.array(kin_yy), t[frames]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("profiles")
    ap.add_argument("--t-start", type=float, required=True, help="first time used (>= 0)")
    ap.add_argument("--blocks", type=int, default=10, help="blocks for the errors (>= 2)")
    ap.add_argument("--csv", help="per-bin table: y, region, sigma_xy, K_xy, predicted")
    o = ap.parse_args()
    if not (o.t_start >= 0):
        fail(f"--t-start = {o.t_start} is invalid: must be >= 0")
    if o.blocks < 2:
        fail(f"--blocks = {o.blocks} is invalid: must be >= 2")
    with h5py.File(o.run, "r") as f:
        prm = f["parameters"].attrs
        if prm.get("walls") != "couette":
            fail(f"{o.run}: /parameters@walls is {prm.get('walls')!r}, not 'couette'")
        if "wall_stress_bottom" not in f["observables"]:
            fail(f"{o.run}: no /observables/wall_stress_bottom (a run with walls records it)")
        yb, yt, V = (float(prm[k]) for k in ("y_bottom", "y_top", "wall_speed"))
        edges = f["particles/all/box/edges"][...]
        tb, tb_e = block_mean(series(f, "wall_stress_bottom", o.t_start), o.blocks)
        tt, tt_e = block_mean(series(f, "wall_stress_top", o.t_start), o.blocks)
        area = edges[0] * edges[2]
        dr, dr_e = block_mean(series(f, "drag_force", o.t_start) / area, o.blocks)
        sb, sb_e = block_mean(series(f, "stress", o.t_start)[:, 0, 1], o.blocks)
        with h5py.File(o.profiles, "r") as pf:
            g = pf["profiles"]
            y = g["y"][...]
            sxy, sxy_e = g["sigma"][:, 0, 1], g["sigma_err"][:, 0, 1]  # (nb, 3, 3)
            syy, syy_e = g["sigma"][:, 1, 1], g["sigma_err"][:, 1, 1]
            region = g["wall_region"][...] if "wall_region" in g else np.zeros(len(y), int)
        w = y[1] - y[0]
        y_edges = np.append(y - 0.5 * w, y[-1] + 0.5 * w)

        def U(yy):
            return V * (2 * np.clip((yy - yb) / (yt - yb), 0, 1) - 1)

        drag, kin, kin_yy, times = snapshot_fields(f, edges, y_edges, o.t_start, U)
    if len(times) < 2:
        fail(f"--t-start {o.t_start}: fewer than 2 snapshots after it")
    fbin, fbin_e = block_mean(drag, o.blocks)
    K, K_e = block_mean(kin, o.blocks)
    Kyy = block_mean(kin_yy, o.blocks)[0]
    # the drag's integral from the bottom wall plane to each bin centre
    lo = np.clip(y_edges[:-1], yb, yt)
    hi = np.clip(y_edges[1:], yb, yt)
    width_in = np.maximum(hi - lo, 0)
    cum = np.cumsum(fbin * width_in) - fbin * np.maximum(np.minimum(y_edges[1:], yt) - y, 0)
    predicted = tb[0] - cum
    core = region == 0
    print(f"{o.run}: window t >= {o.t_start:g}, {len(times)} snapshots, {o.blocks} blocks")
    print(f"wall stresses: tau_bottom {tb[0]:.4f} +- {tb_e[0]:.4f}, tau_top {tt[0]:.4f} +- "
          f"{tt_e[0]:.4f}; normal {tb[1]:.4f} +- {tb_e[1]:.4f}, {tt[1]:.4f} +- {tt_e[1]:.4f}")
    print(f"tau_bottom + tau_top = {tb[0] + tt[0]:.4f} +- {math.hypot(tb_e[0], tt_e[0]):.4f}; "
          f"drag per wall area {dr[0]:.4f} +- {dr_e[0]:.4f}")
    print(f"(tau_bottom - tau_top)/2 = {0.5 * (tb[0] - tt[0]):.4f} +- "
          f"{0.5 * math.hypot(tb_e[0], tt_e[0]):.4f}")
    sc = sxy[core] - K[core]
    err = np.sqrt(sxy_e[core] ** 2 + K_e[core] ** 2)
    dev = sc - predicted[core]
    print(f"interior ({int(core.sum())} bins beyond one large diameter of the walls): "
          f"sigma_xy - K_xy = {sc.mean():.4f} (bins {sc.min():.4f} .. {sc.max():.4f}; K_xy "
          f"{K[core].mean():.4f}); tau_bottom - int f = {predicted[core].mean():.4f}, of which "
          f"{predicted[core].mean() - tb[0]:.4f} from the drag below the interior")
    print(f"difference per bin: mean {dev.mean():.4f}, rms {np.sqrt(np.mean(dev ** 2)):.4f}, "
          f"chi2/bin {np.mean((dev / err) ** 2):.2f} (profile errors only)")
    pn = -(syy[core] - Kyy[core])
    print(f"normal: -(sigma_yy - K_yy) over those bins {pn.mean():.4f} (bins {pn.min():.4f} .. "
          f"{pn.max():.4f}, K_yy mean {Kyy[core].mean():.4f}); walls' "
          f"{0.5 * (tt[1] - tb[1]):.4f} +- {0.5 * math.hypot(tb_e[1], tt_e[1]):.4f}")
    print(f"whole-box pair stress sigma_xy x Ly/gap = {sb * edges[1] / (yt - yb):.4f} +- "
          f"{sb_e * edges[1] / (yt - yb):.4f}")
    if o.csv:
        with open(o.csv, "w") as fh:
            fh.write("y,wall_region,sigma_xy,sigma_xy_err,K_xy,K_xy_err,drag_density,"
                     "tau_bottom_minus_drag_integral,sigma_yy,sigma_yy_err,K_yy\n")
            for row in zip(y, region, sxy, sxy_e, K, K_e, fbin, predicted, syy, syy_e, Kyy):
                fh.write(",".join(f"{v:.6g}" for v in row) + "\n")
        print(f"wrote {o.csv}")


if __name__ == "__main__":
    main()
