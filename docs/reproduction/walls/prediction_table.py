"""The wall-bounded predictions' errors as a markdown table (docs/reproduction/walls/README.md).

Per prediction file (`densus-analyze predict --measured ... -o PREFIX`, PREFIX.h5): phi as RMS
absolute error, J, mu, Theta_s as RMS relative errors, each over every bin of the gap ("all")
and without the bins within the near-wall width of a wall plane ("away"); the predicted P
against the measured one (the mean local P of the bins away from the walls); u as RMS absolute
error over the gap over the wall speed scale (the channel's u_max, the Couette walls' V); the
wall shear stresses predicted and measured (the run's observables over the profile's window).

usage: /usr/bin/python3 prediction_table.py PRED.h5 [PRED2.h5 ...] [--csv FILE]
"""
import argparse
import os

import h5py
import numpy as np


def row(path):
    with h5py.File(path, "r") as f:
        r, m, w = f.attrs, f["measured"].attrs, f["walls"].attrs
        scale = abs(w["u_max"]) if w["flow"] == "channel" else 0.5 * abs(w["v_top"] - w["v_bottom"])
        nb = len(f["prediction/y"])
        return dict(
            prediction=os.path.splitext(os.path.basename(path))[0], flow=str(w["flow"]), bins=nb,
            bins_away=int(w["n_core"]),
            phi_all=float(m["rms_abs_phi"]), phi_away=float(w["rms_abs_phi_core"]),
            J_all=float(m["rms_rel_J"]), J_away=float(w["rms_rel_J_core"]),
            mu_all=float(m["rms_rel_mu"]), mu_away=float(w["rms_rel_mu_core"]),
            Theta_all=float(m["rms_rel_Theta_s"]), Theta_away=float(w["rms_rel_Theta_s_core"]),
            P_pred=float(r["P"]), P_meas=float(m["P"]),
            u_all=float(w["rms_abs_u"]) / scale, u_away=float(w["rms_abs_u_core"]) / scale,
            tau_b_pred=float(w["wall_stress_bottom"]), tau_t_pred=float(w["wall_stress_top"]),
            tau_b_meas=float(w["measured_wall_stress_bottom"]),
            tau_t_meas=float(w["measured_wall_stress_top"]),
            residual=float(r["residual"]))


def pct(x):
    return f"{100 * x:.0f} %" if np.isfinite(x) else "n/a"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("predictions", nargs="+")
    ap.add_argument("--csv")
    a = ap.parse_args()
    rows = [row(p) for p in a.predictions]
    print("| prediction | bins (away) | phi all / away | J all / away | mu all / away | "
          "Theta_s all / away | P pred / meas | u all / away (of the wall speed scale) | "
          "tau_w bottom, top: pred / meas |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['prediction']} | {r['bins']} ({r['bins_away']}) | "
              f"{r['phi_all']:.3f} / {r['phi_away']:.3f} | {pct(r['J_all'])} / {pct(r['J_away'])} | "
              f"{pct(r['mu_all'])} / {pct(r['mu_away'])} | "
              f"{pct(r['Theta_all'])} / {pct(r['Theta_away'])} | "
              f"{r['P_pred']:.4g} / {r['P_meas']:.4g} ({100 * (r['P_pred'] / r['P_meas'] - 1):+.0f} %) | "
              f"{r['u_all']:.3f} / {r['u_away']:.3f} | "
              f"{r['tau_b_pred']:.4f}, {r['tau_t_pred']:.4f} / {r['tau_b_meas']:.4f}, "
              f"{r['tau_t_meas']:.4f} |")
    if a.csv:
        keys = list(rows[0].keys())
        with open(a.csv, "w") as f:
            f.write(",".join(keys) + "\n")
            for r in rows:
                f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k])
                                 for k in keys) + "\n")


if __name__ == "__main__":
    main()
