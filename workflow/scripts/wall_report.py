"""The study report's section on the wall-bounded held-out runs (config unseen: walls).

Per state point: the prediction between the walls (predict's errors away from the walls and
over all bins, the predicted shear stresses on the walls beside the measured ones) and the
measured momentum balance against the walls (`densus-analyze balance` on the seed average:
z of each wall's shear stress and of the drag; rule wall_balance), with the balance figure,
copied next to the report. Imported by study_report.py.
"""
import json
import math
import os
import shutil


def flow_text(w):
    """A wall-bounded run's flow in words (the config's unseen: walls entry)."""
    if w["flow"] == "channel":
        return f"channel between walls, u_max {w['u_max']:g}, gap {w['gap']:g}"
    return f"plane Couette between walls at ∓{w['wall_speed']:g}, gap {w['gap']:g}"


def _num(v, digits=3):
    return f"{v:.{digits}g}" if isinstance(v, (int, float)) and math.isfinite(v) else "—"


def _status(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return "missing"


def prediction_walls(path):
    """The /walls attributes of a prediction file (errors away from the walls, wall stresses
    predicted and measured) and its errors over all bins, or None."""
    try:
        import h5py
        with h5py.File(path, "r") as f:
            if "walls" not in f:
                return None
            d = {k: float(v) for k, v in f["walls"].attrs.items()
                 if not isinstance(v, (str, bytes))}
            m = f["measured"].attrs if "measured" in f else {}
            for k in ("rms_abs_phi", "rms_rel_J", "rms_rel_mu", "rms_rel_Theta_s"):
                d[k + "_all"] = float(m[k]) if k in m else float("nan")
            return d
    except (OSError, KeyError, ImportError):
        return None


def balance(out, key):
    """(status, the balance's numbers or None) of one wall-bounded state point."""
    st = _status(f"{out}/balance/{key}.status")
    if st != "ok":
        return st, None
    try:
        with open(f"{out}/balance/{key}.json") as f:
            return st, next(iter(json.load(f).values()))
    except (OSError, ValueError, StopIteration):
        return "ok, but no balance JSON", None


def _prediction_cells(out, key):
    st = _status(f"{out}/predict/{key}.status")
    w = prediction_walls(f"{out}/predict/{key}.h5") if st == "ok" else None
    if not w:
        return [st.replace("|", "/"), "", "", ""]
    pair = (lambda core, all_: f"{_num(w.get(core))} ({_num(w.get(all_))})")
    err = ", ".join([f"φ {pair('rms_abs_phi_core', 'rms_abs_phi_all')}",
                     f"J {pair('rms_rel_J_core', 'rms_rel_J_all')}",
                     f"μ {pair('rms_rel_mu_core', 'rms_rel_mu_all')}",
                     f"Θ_s {pair('rms_rel_Theta_s_core', 'rms_rel_Theta_s_all')}"])
    tau = (lambda p, m: f"{_num(w.get(p))} ({_num(w.get(m))})")
    return ["ok", err, tau("wall_stress_bottom", "measured_wall_stress_bottom"),
            tau("wall_stress_top", "measured_wall_stress_top")]


def _balance_cells(out, key):
    st, b = balance(out, key)
    if not b:
        return st.replace("|", "/")
    verdict = "closes" if b.get("closes") == 1 else "**does not close**"
    return (f"{verdict}: z {b['z_bottom']:+.2f} bottom, {b['z_top']:+.2f} top, "
            f"{b['z_drag']:+.2f} drag (|z| ≤ {b['max_z']:g})")


def copy_figure(out, key):
    """The balance figure copied into the report's system folder; its link, or None."""
    system, run = key.split("/", 1)
    src = f"{out}/balance/{key}.png"
    if not os.path.exists(src):
        return None
    dst = f"{out}/report/{system}"
    os.makedirs(dst, exist_ok=True)
    for ext in ("png", "svg"):
        if os.path.exists(f"{out}/balance/{key}.{ext}"):
            shutil.copy(f"{out}/balance/{key}.{ext}", f"{dst}/balance_{run}.{ext}")
    return f"{system}/balance_{run}.png"


def walls_section(out, runs):
    """Markdown lines of the wall-bounded runs' section; [] without such runs."""
    keys = [k for k, r in runs.items() if r.get("walls")]
    if not keys:
        return []
    lines = ["### Wall-bounded runs", "",
             "Held-out runs between rough walls (docs/walls.md), never used in fit or collapse. "
             "Prediction: `predict` between the walls (the walls read from the seed-averaged "
             "profile's `/walls`), errors away from the walls (bins farther than one large "
             "diameter from a wall plane) and, in brackets, over all bins; φ absolute, J, μ, "
             "Θ_s relative RMS. τ: the predicted shear stress on each wall, the run's measured "
             "one (its `wall_stress_*`) in brackets. Momentum balance: `densus-analyze balance` "
             "on the seed average, σ_xy of the gap's interior plus the drag below it against "
             "the walls' shear stresses and the drag they took, as z = (profiles − walls) / "
             "combined error (docs/ANALYSIS.md §5c).", "",
             "| system | run | flow | φ̄ | predict | errors away from the walls (all bins) | "
             "τ bottom pred. (meas.) | τ top pred. (meas.) | "
             "momentum balance against the walls |",
             "|---|---|---|---|---|---|---|---|---|"]
    figures = []
    for key in keys:
        r = runs[key]
        system, run = key.split("/", 1)
        cells = [system, run, flow_text(r["walls"]), f"{r['phi']:g}"]
        cells += _prediction_cells(out, key) + [_balance_cells(out, key)]
        lines.append("| " + " | ".join(cells) + " |")
        link = copy_figure(out, key)
        if link:
            figures += [f"![balance {key}]({link})  ",
                        f"*{key}: σ_xy across the gap against the walls' τ_bottom − ∫ f dy, "
                        f"and the drag per volume f. [SVG]({link[:-4]}.svg)*", ""]
    return lines + [""] + figures
