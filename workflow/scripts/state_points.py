#!/usr/bin/env python3
"""Every state point of the study in one CSV, and the steady-state window of every run.

A homogeneous run is one state point (its whole-box /summary, J from the imposed rate); an
inhomogeneous run gives one point per bin. The windows (t_start from MSER unless a start was
given, t_end, number of snapshots averaged) are read from the profile files, where
`densus-analyze profiles` recorded them.
"""
import argparse
import csv
import sys

import h5py


def attr(f, name, default=""):
    v = f.attrs.get(name, default)
    if isinstance(v, bytes):
        v = v.decode()
    return v.item() if hasattr(v, "item") else v


QUANTITIES = ["phi", "phi_overlap", "J", "mu", "Theta_s", "du", "gammadot", "ux"]


def flow_amplitude(f, homogeneous):
    """Half the peak-to-peak of the mean u_x profile over the imposed amplitude kappa (sinusoidal
    runs): of order 0.5 where the suspension flows, ~0 where it has jammed into a solid that only
    drifts (u_x uniform). Empty for homogeneous and tabulated flows (no kappa)."""
    kappa = attr(f, "kappa", 0.0)
    if homogeneous or not kappa or "profiles" not in f:
        return ""
    ux = f["profiles"]["ux"][()]
    return (max(ux) - min(ux)) / 2 / kappa


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--root", required=True, help="folder of the profile files")
    ap.add_argument("--runs", nargs="+", required=True, help="SYSTEM/RUN:ROLE")
    ap.add_argument("--points", required=True)
    ap.add_argument("--windows", required=True)
    a = ap.parse_args(argv)
    head = ["system", "run", "role", "kind", "y"]
    for q in QUANTITIES:
        head += [q, q + "_err"]
    head += ["P", "P_err"]
    win_head = ["system", "run", "role", "flow", "t_start", "t_end", "t_start_method",
                "steady_state_reliable", "n_frames", "n_snapshots_in_file",
                "blocking_plateau_everywhere", "phi_bar", "mu_p", "ux_amplitude_over_kappa"]
    with open(a.points, "w", newline="") as fp, open(a.windows, "w", newline="") as fw:
        wp, ww = csv.writer(fp), csv.writer(fw)
        wp.writerow(head)
        ww.writerow(win_head)
        for item in a.runs:
            key, _, role = item.rpartition(":")
            system, _, run = key.partition("/")
            with h5py.File(f"{a.root}/{key}.h5", "r") as f:
                hom = bool(attr(f, "homogeneous", 0))
                ww.writerow([system, run, role, attr(f, "flow"), attr(f, "t_start"),
                             attr(f, "t_end"), attr(f, "t_start_method"),
                             attr(f, "steady_state_reliable"), attr(f, "n_frames"),
                             attr(f, "n_snapshots_in_file"),
                             attr(f, "blocking_plateau_everywhere"), attr(f, "phi_bar"),
                             attr(f, "mu_p"), flow_amplitude(f, hom)])
                if hom:
                    s = f["summary"].attrs
                    row = [system, run, role, "H", ""]
                    for q in QUANTITIES:
                        row += [s.get(q, ""), s.get(q + "_err", "")]
                    row += [s["P"], s["P_err"]]
                    wp.writerow(row)
                    continue
                p = f["profiles"]
                for b in range(len(p["y"])):
                    row = [system, run, role, "IH", p["y"][b]]
                    for q in QUANTITIES:
                        row += [p[q][b], p[q + "_err"][b]]
                    row += [p["P"][b], p["P_err"][b]]
                    wp.writerow(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
