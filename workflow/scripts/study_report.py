"""The study's report (last rule of the workflow, run by Snakemake's `script:`).

Writes <out>/report/report.md around the per-system reports of `densus-analyze report`:
what was run, steady-state windows, every fitted parameter next to the paper's value, the
optimised weights with their intervals, the prediction errors on held-out flows, and the
run times (Snakemake benchmarks). Numbers only; the reading of them is the reader's (the
committed reproduction adds it in docs/reproduction/README.md).
"""
import csv
import glob
import json
import math
import os
import re
import sys

# Paper values (Bhowmik & Ness 2025; SPEC §7). Keys: (system kind, law, parameter).
# Where the paper gives a value for other mu_p / AR only, the text says which.
PHI_RCP = "≈ 0.64 (φ_RCP)"
PAPER = {
    ("spheres", "F1a_H", "nu"): "≈ 2",
    ("spheres", "F1a_IH", "nu"): "≈ 2",
    ("spheres", "F1a_H", "phi_J"): "φ_J^H(μ_p) < φ_RCP, falls with μ_p",
    ("spheres", "F1a_IH", "phi_J"): PHI_RCP + ", independent of μ_p",
    ("spheres", "F1b", "phi_J^IH"): PHI_RCP,
    ("spheres", "F3", "phi_J^IH"): PHI_RCP,
    ("spheres", "F2", "alpha_1"): "1 (μ_p 0.1), 0.9 (μ_p 0.5)",
    ("spheres", "F2", "alpha_2"): "0.85 (μ_p 0.1), 0.75 (μ_p 0.5)",
    ("spheres", "F2", "alpha_3"): "0.55 (μ_p 0.1 and 0.5)",
    ("rods", "F1b", "phi_J^IH"): "AR-dependent, can differ from φ_RCP",
    ("rods", "F3", "phi_J^IH"): "AR-dependent",
    ("rods", "F2", "alpha_1"): "1.06 (AR 1.5), 0.94 (AR 3)",
    ("rods", "F2", "alpha_2"): "0.83 (AR 1.5), 0.78 (AR 3)",
    ("rods", "F2", "alpha_3"): "0.59 (AR 1.5), 0.48 (AR 3)",
    # mu_J: the paper shows it against mu_p (Fig. 3b inset) and says only that it depends
    # strongly on mu_p, not in which direction; phi_J^H falls with mu_p from phi_RCP
    ("spheres", "mu_J", "mu_J"): "depends strongly on μ_p (Fig. 3b inset)",
    ("rods", "mu_J", "mu_J"): "non-monotonic in AR, largest near AR 1.5 (Fig. 5b inset)",
    ("spheres", "phi_J", "phi_J^H"): "φ_RCP at μ_p → 0, falls with μ_p (Fig. 3b inset)",
    ("rods", "phi_J", "phi_J^H"): "non-monotonic in AR, largest near AR 1.5 (Fig. 5b inset)",
    ("any", "mu_J", "alpha"): "independent of μ_p",
}
PAPER_RATIO = {"spheres": "≈ 2 (μ_p 0.1), ≈ 3 (μ_p 0.5)"}


def fmt(v, e=None):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if e is not None and isinstance(e, (int, float)) and math.isfinite(e) and e > 0:
        d = max(0, 1 - int(math.floor(math.log10(e))))
        return f"{v:.{d}f} ± {e:.{d}f}"
    return f"{v:.4g}"


def _rel(path):
    """A config path as given on the command line, relative to the working directory (the
    repository root) when it lies below it: Snakemake hands it over absolute."""
    r = os.path.relpath(path)
    return path if r.startswith("..") else r


def _amp(v):
    try:
        return f"{float(v):.2f}"
    except ValueError:
        return "—"


def status(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return "missing"


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def param_rows(kind, system, laws, source):
    rows = []
    for law, d in laws.items():
        for name, v in d.items():
            if not isinstance(v, dict) or "value" not in v:
                continue
            paper = PAPER.get((kind, law, name)) or PAPER.get(("any", law, name)) or "—"
            rows.append(f"| {system} | {source} | `{law}` | {name} | {fmt(v['value'], v['error'])} "
                        f"| {paper} |")
    return rows


def bench_number(text):
    """A number of a Snakemake benchmark file; NaN where Snakemake wrote NA (it does for a job
    too short for its resource sampling: a timing-dependent case, seen in the tiny workflow)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def bench_rows(out, rule):
    rows = []
    for p in sorted(glob.glob(f"{out}/benchmarks/{rule}/*/*.tsv")):
        with open(p) as f:
            r = list(csv.DictReader(f, delimiter="\t"))
        if r:
            key = os.path.relpath(p, f"{out}/benchmarks/{rule}")[: -len(".tsv")]
            rows.append((key, bench_number(r[-1].get("s")), bench_number(r[-1].get("cpu_time"))))
    return rows


MU_P, AR = {}, {}  # per system, filled by main() from the config
FIXED_NU = {}  # per sphere system: F1a refitted at nu = 2 (f1a_fixed_nu.py), filled by main()
FIXED_NU_ALL = {}  # the same with every IH point (not only those below phi_J^H)


def _nearest_spheres(mu_p, _ar):
    # the paper gives F2 exponents at mu_p 0.1 and 0.5 only: compare with the nearer one
    return ("μ_p 0.1", (1.0, 0.85, 0.55)) if mu_p < 0.3 else ("μ_p 0.5", (0.9, 0.75, 0.55))


def _nearest_rods(_mu_p, ar):
    if ar is None:
        return None
    return ("AR 1.5", (1.06, 0.83, 0.59)) if ar < 2.25 else ("AR 3", (0.94, 0.78, 0.48))


F2_NEAREST = {"spheres": _nearest_spheres, "rods": _nearest_rods}


def _value_error(v):
    """(value, error) of a fitted parameter; a missing error (a parameter the fit held or
    could not resolve) is NaN, so that every test on it says 'not resolved'."""
    if not (isinstance(v, dict) and "value" in v):
        return None
    e = v.get("error")
    return v["value"], float(e) if isinstance(e, (int, float)) else float("nan")


def _z(d, *errors):
    """d in units of the combined error: NaN when an error is unknown, inf when all are 0."""
    if not all(math.isfinite(e) for e in errors):
        return float("nan")
    return d / math.hypot(*errors) if any(e > 0 for e in errors) else float("inf")


def _sigmas(z):
    return f"{z:.1f} σ" if not math.isnan(z) else "σ unknown"


def _law_value(fit, law, name):
    return _value_error((fit or {}).get("laws", {}).get(law, {}).get(name))


def _get(col, law, name, optimum=False):
    key = "master_curves_optimised_weights" if optimum else "master_curves_paper_weights"
    return _value_error((col or {}).get(key, {}).get(law, {}).get(name))


def findings(out, systems, kinds, runs):
    """The paper's headline findings, each with this study's numbers and a stated test."""
    rows = []
    cols = {s: (load_json(f"{out}/collapse/{s}.json")
                if status(f"{out}/collapse/{s}.status") == "ok" else None) for s in systems}
    fits = {s: (load_json(f"{out}/fit/{s}.json")
                if status(f"{out}/fit/{s}.status") == "ok" else None) for s in systems}
    spheres = [s for s in systems if kinds[s] == "spheres"]
    # 0. phi_J^H (homogeneous, `phi = phi_J^H - B J^beta`) falls with mu_p
    hj = {s: _law_value(fits[s], "phi_J", "phi_J^H") for s in spheres}
    hj = {s: v for s, v in hj.items() if v}
    if len(hj) >= 2:
        (s1, (a, ea)), (s2, (b, eb)) = sorted(hj.items(), key=lambda kv: MU_P[kv[0]])[:2]
        z = _z(a - b, ea, eb)
        def series(s):
            # which homogeneous points the fit rests on: volume- or pressure-imposed (HJ_)
            keys = [k.split("/", 1)[1] for k in runs if k.startswith(s + "/H")]
            nj = sum(k.startswith("HJ_") for k in keys)
            return f" [{len(keys) - nj} volume-imposed, {nj} J-imposed points]" if nj else ""
        rows.append("| φ_J^H falls with μ_p (Fig. 3b inset) | "
                    + ", ".join(f"{s} (μ_p {MU_P[s]:g}): {fmt(*v)}{series(s)}"
                                for s, v in hj.items())
                    + f" | φ_J^H(μ_p {MU_P[s1]:g}) − φ_J^H(μ_p {MU_P[s2]:g}) = {a - b:.3g} = "
                    f"{_sigmas(z)} > 2 σ: {'yes' if z > 2 else 'no'} |")
    # 1. phi_J^IH close to random close packing and independent of mu_p (spheres)
    for law, name in (("F1a_IH", "phi_J"), ("F1b", "phi_J^IH"), ("F3", "phi_J^IH")):
        vals = {s: _get(cols[s], law, name) for s in spheres}
        vals = {s: v for s, v in vals.items() if v}
        if not vals:
            continue
        resolved = all(0 < v[1] <= 0.03 for v in vals.values())
        near = all(abs(v[0] - 0.64) <= max(0.02, 2 * v[1]) for v in vals.values())
        text = ", ".join(f"{s}: {fmt(*v)}" for s, v in vals.items())
        same = ""
        if len(vals) >= 2:
            (a, ea), (b, eb) = list(vals.values())[:2]
            z = _z(abs(a - b), ea, eb)
            same = f"; difference between the first two {abs(a - b):.3g} = {_sigmas(z)}"
        rows.append(f"| φ_J^IH from `{law}` ≈ φ_RCP ≈ 0.64, independent of μ_p | {text}{same} | "
                    f"within max(0.02, 2σ) of 0.64 (σ ≤ 0.03 to count): "
                    f"{('yes' if near else 'no') if resolved else 'not resolved'} |")
        # the inhomogeneous flows jam above the homogeneous phi_J^H (the paper's central point)
        above = []
        for s, (v, e) in (vals.items() if law != "F1a_IH" else ()):  # F1a_IH: phi < phi_J^H only
            h = _law_value(fits[s], "phi_J", "phi_J^H")
            if h:
                z = _z(v - h[0], e, h[1])
                above.append((s, v - h[0], z))
        if above:
            rows.append(f"| φ_J^IH (`{law}`) > φ_J^H: inhomogeneous flow reaches denser states | "
                        + ", ".join(f"{s}: φ_J^IH − φ_J^H = {d:.3g} ({_sigmas(z)})" for s, d, z in above)
                        + " | difference > 2 σ: "
                        + ", ".join(f"{'yes' if z > 2 else 'no'}" for _, _, z in above) + " |")
    # 2. eta_0^IH / eta_0^H about 2-3
    for s in spheres:
        h, ih = _get(cols[s], "F1a_H", "ln_eta_0"), _get(cols[s], "F1a_IH", "ln_eta_0")
        if h and ih:
            r = math.exp(ih[0] - h[0])
            e = r * math.hypot(ih[1], h[1])
            ok = 1.5 <= r <= 3.5
            rows.append(f"| η_0^IH/η_0^H ≈ 2–3 ({s}) | {fmt(r, e)} | in [1.5, 3.5] (error ≤ 50% to "
                        f"count): {('yes' if ok else 'no') if e <= 0.5 * r else 'not resolved'} |")
        elif ih:
            rows.append(f"| η_0^IH/η_0^H ≈ 2–3 ({s}) | no F1a_H fit (it needs ≥ 5 homogeneous "
                        f"points) | not tested |")
        for sel, fx in (("IH φ < φ_J^H", FIXED_NU.get(s)), ("all IH", FIXED_NU_ALL.get(s))):
            if not fx:
                continue
            r, e = fx["ratio"], fx["ratio_err"]
            ok = 1.5 <= r <= 3.5
            edge = fx["H"]["at_edge"] or fx["IH"]["at_edge"]
            note = " (a φ_J on the densest data point: not resolved)" if edge else ""
            rows.append(f"| η_0^IH/η_0^H ≈ 2–3 at a common ν = {fx['nu']:g} ({s}, {sel}) | "
                        f"{fmt(r, e)}{note} | in [1.5, 3.5] (error ≤ 50% to count): "
                        f"{('yes' if ok else 'no') if e <= 0.5 * r and not edge else 'not resolved'} |")
            (ph, eh), (pi, ei) = ((fx[k]["phi_J"], fx[k]["phi_J_err"]) for k in ("H", "IH"))
            z = (pi - ph) / math.hypot(ei, eh) if ei > 0 or eh > 0 else float("inf")
            near = abs(pi - 0.64) <= max(0.02, 2 * ei)
            rows.append(f"| φ_J^IH ≈ φ_RCP ≈ 0.64 and > φ_J^H, F1a at ν = {fx['nu']:g} ({s}, {sel}) | "
                        f"φ_J^IH {fmt(pi, ei)}, φ_J^H {fmt(ph, eh)}{note}: difference "
                        f"{pi - ph:.3g} = {z:.1f} σ | φ_J^IH within max(0.02, 2σ) of 0.64 (σ ≤ 0.03 "
                        f"to count): "
                        f"{('yes' if near else 'no') if 0 < ei <= 0.03 and not edge else 'not resolved'}; "
                        f"difference > 2 σ: {('yes' if z > 2 else 'no') if not edge else 'not resolved'} |")
        for law, which in (("F1a_H", "homogeneous"), ("F1a_IH", "inhomogeneous")):
            nu = _get(cols[s], law, "nu")
            if nu:
                ok = abs(nu[0] - 2) <= max(0.3, 2 * nu[1])
                rows.append(f"| ν ≈ 2 in F1a ({s}, {which}) | {fmt(*nu)} | within max(0.3, 2σ) of 2 "
                            f"(σ ≤ 0.5 to count): "
                            f"{('yes' if ok else 'no') if 0 < nu[1] <= 0.5 else 'not resolved'} |")
    # 2b. phi_J^IH of F1a at the common nu, compared across mu_p (the paper: independent of mu_p)
    fx = {s: FIXED_NU[s]["IH"] for s in spheres if s in FIXED_NU and not FIXED_NU[s]["IH"]["at_edge"]}
    if len(fx) >= 2:
        (s1, a), (s2, b) = sorted(fx.items(), key=lambda kv: MU_P[kv[0]])[:2]
        d = a["phi_J"] - b["phi_J"]
        e = math.hypot(a["phi_J_err"], b["phi_J_err"])
        z = abs(d) / e if e > 0 else float("inf")
        rows.append("| φ_J^IH independent of μ_p (F1a at ν = 2, IH φ < φ_J^H) | "
                    + ", ".join(f"{s} (μ_p {MU_P[s]:g}): {fmt(v['phi_J'], v['phi_J_err'])}"
                                for s, v in fx.items())
                    + f" | difference {d:.3g} ± {e:.2g} = {z:.1f} σ < 2 σ: "
                    f"{'yes' if z < 2 else 'no'} |")
    # 3. the paper's weights are (close to) optimal; exponents of F2
    for s in systems:
        col = cols[s]
        if not col:
            continue
        for rel, o in col.get("optimised_weights", {}).items():
            lo, hi = o["S_plus_1_interval"]
            inside = lo <= o["paper_value"] <= hi
            rows.append(f"| paper's weight {o['weight']} = {fmt(o['paper_value'])} of {rel} is optimal "
                        f"({s}) | optimum {fmt(o['optimum'])}, S+1 interval [{fmt(lo)}, {fmt(hi)}], "
                        f"S(paper)/S_min = {fmt(o['S_at_paper_value'] / o['S_min'])} | paper value "
                        f"inside the interval: {'yes' if inside else 'no'} |")
        a = [_get(col, "F2", f"alpha_{k}") for k in (1, 2, 3)]
        if all(a):
            paper = "1, 0.85, 0.55 (μ_p 0.1); 0.9, 0.75, 0.55 (μ_p 0.5)" if kinds[s] == "spheres" \
                else "1.06, 0.83, 0.59 (AR 1.5); 0.94, 0.78, 0.48 (AR 3)"
            dec = a[0][0] > a[1][0] > a[2][0]
            rows.append(f"| F2 exponents fall with decreasing J: {paper} ({s}) | "
                        f"{', '.join(fmt(*x) for x in a)} | α_1 > α_2 > α_3: {'yes' if dec else 'no'} |")
            ref = F2_NEAREST[kinds[s]](MU_P[s], AR.get(s))
            if ref:
                tag, vals = ref
                agree = [abs(x[0] - v) <= max(0.05, 2 * x[1]) if 0 < x[1] <= 0.15 else None
                         for x, v in zip(a, vals)]
                rows.append(f"| F2 exponents equal the paper's at {tag}: "
                            f"{', '.join(f'{v:g}' for v in vals)} ({s}) | "
                            f"{', '.join(fmt(*x) for x in a)} | each within max(0.05, 2σ) (σ ≤ 0.15 to count): "
                            + ", ".join({True: 'yes', False: 'no', None: 'not resolved'}[g]
                                        for g in agree) + " |")
    rows += prediction_findings(out, runs)
    if not rows:
        return []
    return ["## The paper's findings at this scale", "",
            "Each row states the test applied; 'no' means the finding is not reproduced by "
            "these data at this scale (or the data cannot resolve it), not that the paper is "
            "wrong. Prediction errors per run: next section.", "",
            "| finding (paper) | this study | test |", "|---|---|---|"] + rows + [""]


def _wall_report():
    """workflow/scripts/wall_report.py (main() puts the script folder on the path first)."""
    here = os.path.dirname(os.path.abspath(__file__))
    if here not in sys.path:
        sys.path.append(here)
    import wall_report
    return wall_report


def flow_of(r):
    """The imposed flow of a run, in words: Kolmogorov kappa, the two-harmonic kappa1, kappa2,
    a tabulated U(y), or a flow between walls."""
    if r.get("walls"):
        return _wall_report().flow_text(r["walls"])
    th = r.get("two_harmonic")
    if th:
        return f"two-harmonic κ1 {th['kappa1']:g}, κ2 {th['kappa2']:g}"
    tab = r.get("tabulated")
    if tab:
        return f"tabulated U(y) {os.path.basename(tab['file'])}, Ly {tab['ly']:g}"
    k = re.search(r"--kappa (\S+)", r.get("args", ""))
    return f"Kolmogorov κ {float(k.group(1)):g}" if k else "—"


def band_coverage(txt):
    """Fraction of measured bins inside the prediction's 68 % band, per quantity, from predict's
    text: {"phi": (fraction, inside, bins), ...} and "P" -> "inside"/"outside"; {} without a band.
    predict writes "phi 0.75 (30/40; 36 with error bars), ..."; files of older versions
    "phi 30/40, ...": both are read, the fraction computed from the counts."""
    line = re.search(r"inside the band[^:]*:(.*)$", txt, flags=re.M)
    if not line:
        return {}
    body = line.group(1)
    cov = {}
    for q in PRED_Q:
        m = re.search(rf"(?:^|[\s,]){re.escape(q)} (?:(\S+) \()?(\d+)/(\d+)", body)
        if m:
            k, n = int(m.group(2)), int(m.group(3))
            cov[q] = (k / n if n else float("nan"), k, n)
    pm = re.search(r"\bP (inside|outside)", body)
    if pm:
        cov["P"] = pm.group(1)
    return cov


# a band that holds every measured bin is wider than the scatter it should carry
BAND_NOMINAL = 0.68


def coverage_text(cov):
    """The band column: fraction inside per quantity, a band holding every bin flagged."""
    if not cov:
        return "—"
    parts = []
    for q, sym in zip(PRED_Q, ("φ", "J", "μ", "Θ_s")):
        if q in cov:
            f, k, n = cov[q]
            parts.append(f"{sym} {f:.2f}" + (" **too wide**" if n and k == n else ""))
    if "P" in cov:
        parts.append(f"P {cov['P']}")
    return ", ".join(parts)


def calibrated_parameters(txt):
    """The calibrated closure's parameters from predict's text: {law: {name: (value, error)}};
    {} when predict did not calibrate, or did not record them (older versions)."""
    head = txt.find("calibrated closure parameters")
    if head < 0:
        return {}
    laws = {}
    for line in txt[head:].splitlines()[1:]:
        m = re.match(r"^ {4}(\S+): (.*)$", line)
        if not m:
            break
        laws[m.group(1)] = {
            n: (float(v), float(e))
            for n, v, e in re.findall(r"(\S+) = (\S+) \+- ([^,\s]+)", m.group(2))}
    return laws


def prediction(out, key, folder="predict"):
    """(status, errors) of one prediction; errors: dict phi, J, mu, Theta_s (RMS relative),
    phi_abs (RMS absolute), P_ratio, coverage (band_coverage), band (its text), closure
    (calibrated_parameters) or None. folder: predict (the config's weights) or
    predict_weights/<set> (analysis.weights_also)."""
    st = status(f"{out}/{folder}/{key}.status")
    if st != "ok":
        return st, None
    try:
        with open(f"{out}/{folder}/{key}.txt") as f:
            txt = f.read()
    except OSError:
        return "ok, but no text output", None
    m = re.search(r"RMS relative error phi (\S+), J (\S+), mu (\S+), Theta_s (\S+)", txt)
    if not m:
        return "ok, but no RMS errors in its output", None
    err = dict(zip(("phi", "J", "mu", "Theta_s"), (float(x.rstrip(",;")) for x in m.groups())))
    a = re.search(r"RMS absolute error phi ([^;,\s]+)", txt)
    err["phi_abs"] = float(a.group(1)) if a else float("nan")
    p = re.search(r"^\s*P = ([^,\s]+),", txt, flags=re.M)
    pm = re.search(r"measured P = ([^,)\s]+)", txt)
    err["P_ratio"] = float(p.group(1)) / float(pm.group(1)) if p and pm else float("nan")
    err["coverage"] = band_coverage(txt)
    err["band"] = coverage_text(err["coverage"]) if err["coverage"] else ""
    err["closure"] = calibrated_parameters(txt)
    return st, err


def read_prediction(path):
    """Predicted and measured values per bin (|mu|), the measured errors, and P predicted (with
    its 68 % band where there is one) and measured, of one prediction file; None without
    measured profiles or h5py."""
    try:
        import h5py
        import numpy as np
        with h5py.File(path, "r") as f:
            if "measured" not in f:
                return None
            pr, m = f["prediction"], f["measured"]
            d = {"P": float(f.attrs["P"]), "P_meas": float(m.attrs["P"])}
            if "bands" in f:
                d["P_band"] = (float(f["bands"].attrs["P_lo"]), float(f["bands"].attrs["P_hi"]))
            for q in PRED_Q:
                pred, meas = pr[q][()], m[q][()]
                n = min(len(pred), len(meas))  # equal: predict compares bin by bin
                d[q] = np.abs(pred[:n]) if q == "mu" else pred[:n]
                d[q + "_meas"] = np.abs(meas[:n]) if q == "mu" else meas[:n]
                d[q + "_err"] = m[q + "_err"][()][:n]
            return d
    except (OSError, KeyError, ImportError):
        return None


PARITY_AXES = (("P", "$P$ (units $\\eta = a = 1$)", False), ("phi", "$\\phi$", False),
               ("J", "$J$", True), ("mu", "$|\\mu|$", False), ("Theta_s", "$\\Theta_s$", True))


def parity_figure(out, system, runs, folder, stem, weights="paper"):
    """Predicted against measured for every prediction of one system: P per run (bar: its
    68 % band), phi, J, |mu|, Theta_s per bin (bar: the measured error); held-out runs filled,
    in-sample runs open. Writes stem.png and stem.svg; returns the runs drawn (role, key)."""
    data = []
    for key, r in runs.items():
        if not key.startswith(system + "/") or r["role"] not in ("unseen", "inhomogeneous"):
            continue
        if status(f"{out}/{folder}/{key}.status") != "ok":
            continue
        d = read_prediction(f"{out}/{folder}/{key}.h5")
        if d:
            data.append((key, r, d))
    if not data:
        return []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        return []
    # held-out runs first, then by phi_bar: the legend reads in that order
    data.sort(key=lambda t: (t[1]["role"] != "unseen", t[1]["phi"], t[0]))
    fig, axes = plt.subplots(2, 3, figsize=(13.5, 8.6))
    axes = axes.ravel()
    colours = plt.get_cmap("tab10").colors
    marks = "osD^vP*Xph"
    for ax, (q, label, log) in zip(axes, PARITY_AXES):
        lo, hi = np.inf, -np.inf
        for i, (key, r, d) in enumerate(data):
            held = r["role"] == "unseen"
            c = colours[i % len(colours)]
            style = dict(marker=marks[i % len(marks)], ls="none", ms=7 if q == "P" else 4.5,
                         mec=c, mfc=c if held else "white", ecolor=c, elinewidth=0.8,
                         capsize=2 if q == "P" else 0, alpha=0.9, zorder=3 if held else 2)
            if q == "P":
                x, y = np.array([d["P_meas"]]), np.array([d["P"]])
                yerr = None
                if "P_band" in d:
                    yerr = np.array([[d["P"] - d["P_band"][0]], [d["P_band"][1] - d["P"]]])
                ax.errorbar(x, y, yerr=yerr, **style)
                vals = [x[0], y[0]] + (list(d["P_band"]) if "P_band" in d else [])
            else:
                x, y, e = d[q + "_meas"], d[q], d[q + "_err"]
                ok = np.isfinite(x) & np.isfinite(y)
                if log:
                    ok &= (x > 0) & (y > 0)
                    e = np.minimum(e, 0.95 * x)  # keep the bar's lower end on the log axis
                ax.errorbar(x[ok], y[ok], xerr=e[ok], **style)
                vals = list(x[ok]) + list(y[ok])
            if vals:
                lo, hi = min(lo, min(vals)), max(hi, max(vals))
        if np.isfinite(lo) and hi > lo:
            pad = (hi / lo) ** 0.08 if log else 0.08 * (hi - lo)
            a, b = (lo / pad, hi * pad) if log else (lo - pad, hi + pad)
            ax.plot([a, b], [a, b], "k--", lw=1, zorder=1)
            ax.set_xlim(a, b)
            ax.set_ylim(a, b)
        if log:
            ax.set_xscale("log")
            ax.set_yscale("log")
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("measured " + label)
        ax.set_ylabel("predicted " + label)
        ax.set_title(("per run (bar: 68 % band)" if q == "P" else "per bin (bar: measured error)"),
                     fontsize=10)
        ax.grid(alpha=0.3)
    leg = axes[5]
    leg.axis("off")
    handles = []
    for i, (key, r, d) in enumerate(data):
        held = r["role"] == "unseen"
        c = colours[i % len(colours)]
        handles.append(plt.Line2D([], [], marker=marks[i % len(marks)], ls="none", ms=7, mec=c,
                                  mfc=c if held else "white",
                                  label=f"{key.split('/', 1)[1]} (φ̄ {r['phi']:g}, "
                                        f"{'held out' if held else 'in-sample'})"))
    handles.append(plt.Line2D([], [], color="k", ls="--", label="predicted = measured"))
    leg.legend(handles=handles, loc="center", frameon=False, fontsize=10,
               title="filled: held out; open: in the collapse")
    fig.suptitle(f"Predicted against measured, {system} ({weights} weights)", fontsize=13)
    fig.tight_layout()
    os.makedirs(os.path.dirname(stem), exist_ok=True)
    # no date and fixed element ids: a rerun on the same data writes the same files
    plt.rcParams["svg.hashsalt"] = "densus"
    for ext in ("png", "svg"):
        fig.savefig(f"{stem}.{ext}", dpi=110, metadata={"Date": None})
    plt.close(fig)
    return [(r["role"], key) for key, r, d in data]


def _profile(path):
    """Box P and the phi (overlap), J profiles with errors of one profile file, or None."""
    try:
        import h5py
        with h5py.File(path, "r") as f:
            p = f["profiles"]
            return dict(P=float(f["summary"].attrs["P"]), P_err=float(f["summary"].attrs["P_err"]),
                        homogeneous=bool(f.attrs.get("homogeneous", 0)),
                        phi=p["phi_overlap"][()], phi_err=p["phi_overlap_err"][()],
                        J=p["J"][()], J_err=p["J_err"][()])
    except (OSError, KeyError, ImportError):
        return None


def seed_spread_section(out, points):
    """How far the seeds of one state point differ, next to the runs' own (block) errors."""
    rows = []
    for key, pt in points.items():
        if len(pt.get("runs", [])) < 2:
            continue
        prof = [_profile(f"{out}/profiles/{k}.h5") for k in pt["runs"]]
        if any(p is None for p in prof):
            continue
        P = [p["P"] for p in prof]
        mean = sum(P) / len(P)
        sd = math.sqrt(sum((x - mean) ** 2 for x in P) / (len(P) - 1))
        perr = math.sqrt(sum(p["P_err"] ** 2 for p in prof) / len(prof))
        cells = [key, pt["role"], ", ".join(f"{x:.4g}" for x in P),
                 f"{sd / mean:.3f}" if mean else "—", f"{perr / mean:.3f}" if mean else "—"]
        if prof[0]["homogeneous"]:
            cells += ["—", "—", "—"]
        else:
            a, b = prof[0], prof[1]
            n = len(a["phi"])
            dphi = math.sqrt(sum((a["phi"][i] - b["phi"][i]) ** 2 for i in range(n)) / n)
            ephi = math.sqrt(sum(a["phi_err"][i] ** 2 + b["phi_err"][i] ** 2 for i in range(n)) / n)
            rel = [abs(a["J"][i] - b["J"][i]) / (0.5 * (a["J"][i] + b["J"][i]))
                   for i in range(n) if a["J"][i] + b["J"][i] > 0]
            dj = math.sqrt(sum(r * r for r in rel) / len(rel)) if rel else float("nan")
            cells += [f"{dphi:.4f}", f"{ephi:.4f}", f"{dj:.3f}"]
        rows.append("| " + " | ".join(cells) + " |")
    if not rows:
        return []
    return ["## Seed spread", "",
            "Each state point was run with every seed; here is how far the seeds differ. P: the "
            "box pressure of each seed, its relative standard deviation over the seeds and the "
            "runs' own relative block error (rms). Sinusoidal runs: RMS over the bins of the "
            "difference of φ (overlap) between the first two seeds, the RMS of its expected size "
            "from the block errors (sqrt(e1² + e2²)), and the RMS relative difference of J. A "
            "spread well above the block error is seed-to-seed variation (different packings, "
            "layering) that one run per state point would hide.", "",
            "| state point | role | P per seed | sd(P)/P | block error(P)/P | RMS Δφ seeds 1–2 | "
            "expected from block errors | RMS ΔJ/J seeds 1–2 |",
            "|---|---|---|---|---|---|---|---|"] + rows + [""]


PRED_Q = ("phi", "J", "mu", "Theta_s")
# "reasonably accurate" (the paper's words) made a test: RMS relative error of phi at most 5 %
# and of J, mu, Theta_s at most 30 % (the measured profiles' own scatter is ~10-20 % per bin)
PRED_TOL = {"phi": 0.05, "J": 0.3, "mu": 0.3, "Theta_s": 0.3}


ERR_HEAD = ("| system | run | role | flow | φ̄ | status | P pred / meas | φ RMS (abs.) | J | μ | "
            "Θ_s | measured bins inside the 68 % band |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|")


def error_rows(out, runs, folder="predict"):
    """One row per prediction (held-out runs first): the errors of the report's one table."""
    rows, done = [], []
    keys = [k for k, r in runs.items() if r["role"] in ("unseen", "inhomogeneous")]
    keys.sort(key=lambda k: runs[k]["role"] != "unseen")
    for key in keys:
        r = runs[key]
        st, err = prediction(out, key, folder)
        sys_, run = key.split("/", 1)
        role = "held out" if r["role"] == "unseen" else "in-sample"
        cells = f"| {sys_} | {run} | {role} | {flow_of(r)} | {r['phi']:g} |"
        if err:
            rows.append(f"{cells} ok | {fmt(err['P_ratio'])} | {fmt(err['phi_abs'])} | "
                        + " | ".join(f"{err[q]:.3g}" for q in PRED_Q[1:])
                        + f" | {err['band'] or '—'} |")
            done.append((key, r, err))
        else:
            rows.append(f"{cells} {st.replace('|', '/')} | | | | | | |")
    return rows, done


def closure_table(out, runs, systems, folder="predict"):
    """The calibrated closure's parameters (one calibration per system and weight set: every
    prediction of the system calibrates on the same IH points) next to the collapse's fit."""
    lines = []
    for s in systems:
        found = None
        for key, r in runs.items():
            if key.startswith(s + "/") and r["role"] in ("unseen", "inhomogeneous"):
                st, err = prediction(out, key, folder)
                if err and err["closure"]:
                    found = (key, err["closure"])
                    break
        if not found:
            continue
        col = load_json(f"{out}/collapse/{s}.json") or {}
        weights = "master_curves_optimised_weights" if folder != "predict" else \
            "master_curves_paper_weights"
        fitted = col.get(weights, {})
        lines += [f"| law | parameter | collapse ({s}) | calibrated closure | shift / collapse σ |",
                  "|---|---|---|---|---|"]
        for law, pars in found[1].items():
            for name, (v, e) in pars.items():
                c = _value_error(fitted.get(law, {}).get(name))
                z = _z(v - c[0], c[1]) if c else float("nan")
                # the text gives 6 digits: equal to those, the calibration left it alone
                same = c and math.isclose(v, c[0], rel_tol=1e-5, abs_tol=1e-9) and \
                    math.isclose(e, c[1], rel_tol=1e-2)
                shift = "not calibrated" if same else (
                    f"{z:+.1f}" if math.isfinite(z) else "—")
                lines.append(f"| `{law}` | {name} | {fmt(*c) if c else '—'} | {fmt(v, e)} | "
                             f"{shift} |")
        lines += ["", f"(read from the output of `{folder}/{found[0]}`)", ""]
    return lines


def predictions_section(out, runs, weights="paper", weights_also=(), systems=()):
    rows, done = error_rows(out, runs)
    held = [d for d in done if d[1]["role"] == "unseen"]
    n_held = sum(r["role"] == "unseen" for r in runs.values())
    lines = ["## Predictions from U(y) alone", "",
             "`densus-analyze predict --measured`: the profiles predicted from the imposed U(y) "
             f"alone (scaling relations of the collapse, `--weights {weights}`) against the "
             "simulated ones (each state point's profile averaged over its seeds, `average/`). "
             "Held-out runs were never used in fit or collapse: Kolmogorov runs at a φ̄ (and κ) "
             "not in the collapse, as the paper's Fig. 7, and flow shapes the paper never tried "
             "(two-harmonic, tabulated U(y), channel and Couette flow between walls: their own "
             "table below); in-sample runs are those of the collapse, for reference.", "",
             "Errors: φ as the RMS over the bins of φ_pred − φ_meas; J, μ, Θ_s as the RMS "
             "relative error sqrt(mean(((pred − meas)/meas)²)); P as the ratio of the predicted "
             "to the measured mean pressure. Last column: the fraction of measured bins whose "
             f"value lies inside the prediction's 68 % band (nominal {BAND_NOMINAL:g}); a band "
             "that holds every bin is marked **too wide**: it is wider than the spread of the "
             "data about the prediction, so it overstates the uncertainty.", ""]
    if rows:
        lines += list(ERR_HEAD) + rows + [""]
    else:
        lines += ["No predictions in this config.", ""]
    if held:
        mean = {q: sum(e[q] for _, _, e in held) / len(held) for q in PRED_Q}
        mean_abs = sum(e["phi_abs"] for _, _, e in held) / len(held)
        ok = [k for k, _, e in held if all(e[q] <= PRED_TOL[q] for q in PRED_Q)]
        lines += [f"Mean over the {len(held)} held-out predictions that converged: φ "
                  f"{mean_abs:.3g} (abs.; relative {mean['phi']:.3g}), "
                  + ", ".join(f"{q} {mean[q]:.3g}" for q in PRED_Q[1:])
                  + f". Within φ ≤ {PRED_TOL['phi']:g} (relative) and J, μ, Θ_s ≤ "
                  f"{PRED_TOL['J']:g}: {len(ok)} of {n_held} held-out runs"
                  + (f" ({', '.join(ok)})" if ok else "") + ".", ""]
    wide = [(k, q) for k, _, e in done for q in PRED_Q
            if q in e["coverage"] and e["coverage"][q][1] == e["coverage"][q][2] > 0]
    if wide:
        lines += [f"**Bands too wide**: {len(wide)} of the bands hold every measured bin ("
                  + ", ".join(f"{k.split('/', 1)[1]} {q}" for k, q in wide)
                  + "); their width, not the prediction, is what these rows question.", ""]
    for s in systems:
        drawn = parity_figure(out, s, runs, "predict", f"{out}/report/{s}/parity", weights)
        if drawn:
            lines += [f"![parity {s}]({s}/parity.png)  ",
                      f"*{s}: predicted against measured, every prediction of the table above "
                      f"({sum(r == 'unseen' for r, _ in drawn)} held out, filled; "
                      f"{sum(r != 'unseen' for r, _ in drawn)} in-sample, open). "
                      f"[SVG]({s}/parity.svg)*", ""]
    lines += _wall_report().walls_section(out, runs)
    closure = closure_table(out, runs, systems)
    if closure:
        lines += ["### The calibrated closure", "",
                  "The closure's master curves after the joint calibration on the IH points "
                  "(`predict`, docs/predict.md): value ± one standard deviation from the "
                  "calibration's covariance (scaled by its χ²/dof), next to the collapse's own "
                  "fit. The 68 % bands are drawn from this covariance.", ""] + closure
    for w in weights_also:
        rows_w, done_w = error_rows(out, runs, f"predict_weights/{w}")
        lines += [f"### The same runs with `--weights {w}` (the main table: `--weights {weights}`)",
                  "", f"{len(done_w)} of {len(rows_w)} converge (the optimised weights: report "
                  "section \"Optimised weights\", moved where needed so that the F1b closure "
                  "stays invertible).", ""] + list(ERR_HEAD) + rows_w + [""]
    return lines


def prediction_findings(out, runs):
    """Findings row: the paper calls its predictions of held-out flows reasonably accurate."""
    held = [k for k, r in runs.items() if r["role"] == "unseen"]
    if not held:
        return []
    parts, n_ok = [], 0
    for k in held:
        st, err = prediction(out, k)
        if err:
            good = all(err[q] <= PRED_TOL[q] for q in PRED_Q)
            n_ok += good
            parts.append(f"{k}: " + ", ".join(f"{q} {err[q]:.2g}" for q in PRED_Q))
        else:
            parts.append(f"{k}: not converged")
    return ["| predictions of held-out flows \"reasonably accurate\" | RMS relative errors: "
            + "; ".join(parts) + f" | φ ≤ {PRED_TOL['phi']:g} and J, μ, Θ_s ≤ {PRED_TOL['J']:g}: "
            f"{n_ok} of {len(held)} |"]


def main(sm):
    out = sm.params.out
    # the predictions are per state point (compared with the profile averaged over its seeds)
    runs = sm.params.points
    seeds = list(sm.params.seeds)
    systems = sm.params.systems
    for s, v in sm.config["systems"].items():
        MU_P[s], AR[s] = v["mu_p"], v.get("aspect_ratio")
    sys.path.insert(0, sm.scriptdir or os.path.dirname(os.path.abspath(__file__)))
    from f1a_fixed_nu import ratio_fixed_nu
    for s in systems:
        if sm.params.kinds[s] == "spheres" and status(f"{out}/collapse/{s}.status") == "ok":
            try:
                fx = ratio_fixed_nu(f"{out}/collapse/{s}.h5", nu=2.0)
            except (OSError, KeyError, ValueError) as e:
                print(f"study_report: {s}: F1a at fixed nu not fitted ({e})", file=sys.stderr)
                fx = None
            if fx:
                FIXED_NU[s] = fx
                try:
                    fa = ratio_fixed_nu(f"{out}/collapse/{s}.h5", nu=2.0, all_ih=True)
                except (OSError, KeyError, ValueError):
                    fa = None
                if fa:
                    FIXED_NU_ALL[s] = fa
    lines = [f"# densus study `{sm.params.name}`", "",
             sm.params.description.strip(), "",
             "Made by the Snakemake workflow in `workflow/` "
             f"(`snakemake --cores N --configfile {_rel(sm.params.configfile)}`); every number below "
             "is read from the result files of this run. Methods: docs/ANALYSIS.md; physics: "
             "SPEC §6–8; paper: Bhowmik & Ness, J. Rheol. 69, 423 (2025).", "",
             f"Every state point was run with {len(seeds)} seed(s) ({', '.join(map(str, seeds))}; "
             "run names end in `_s<seed>`); fit and collapse use every seed's profiles, the "
             "predictions are compared with the profiles averaged over the seeds.", "",
             "Files next to this report: `state_points.csv` (every state point: homogeneous runs "
             "one row, inhomogeneous runs one row per bin, values and errors), "
             "`steady_state.csv` (the averaging window of every run, chosen by MSER), one folder "
             "per system with its figures (PNG, SVG, gnuplot data and scripts).", ""]

    lines += ["## Runs and steady-state windows", "",
              "Last column: half the peak-to-peak of the mean u_x(y) over κ for sinusoidal runs "
              "(≈ 0 means the suspension jammed into a drifting solid instead of flowing).", "",
              "| system | run | role | t_start | t_end | chosen by | reliable | snapshots averaged "
              "| u_x amplitude / κ |",
              "|---|---|---|---|---|---|---|---|---|"]
    with open(sm.input.windows) as f:
        for r in csv.DictReader(f):
            lines.append(f"| {r['system']} | {r['run']} | {r['role']} | {fmt(float(r['t_start']))} | "
                         f"{fmt(float(r['t_end']))} | {r['t_start_method']} | "
                         f"{'yes' if r['steady_state_reliable'] in ('1', 'True') else 'no'} | "
                         f"{r['n_frames']} | {_amp(r.get('ux_amplitude_over_kappa', ''))} |")
    lines.append("")

    lines += ["## Fitted parameters next to the paper's", "",
              "Homogeneous laws (`fit`, Eqs. 5–8) and master curves with the paper's weights "
              "(`collapse`, Eqs. 9–20). Errors are one standard deviation (fit covariance, "
              "scaled by sqrt(χ²/dof) where that exceeds 1). Amplitudes are logarithms.", "",
              "| system | from | law | parameter | value | paper |", "|---|---|---|---|---|---|"]
    ratio_rows, weight_rows, notes, constraint_notes = [], [], [], []
    for s in systems:
        kind = sm.params.kinds[s]
        fs = status(f"{out}/fit/{s}.status")
        fit = load_json(f"{out}/fit/{s}.json") if fs == "ok" else None
        if fit:
            lines += param_rows(kind, s, fit["laws"], "fit (H)")
        else:
            notes.append(f"- {s}: fit {fs}")
        cs = status(f"{out}/collapse/{s}.status")
        col = load_json(f"{out}/collapse/{s}.json") if cs == "ok" else None
        if not col:
            notes.append(f"- {s}: collapse {cs}")
            continue
        lines += param_rows(kind, s, col["master_curves_paper_weights"], "collapse")
        laws = col["master_curves_paper_weights"]
        if "F1a_H" in laws and "F1a_IH" in laws:
            h, ih = _value_error(laws["F1a_H"]["ln_eta_0"]), _value_error(laws["F1a_IH"]["ln_eta_0"])
            d = ih[0] - h[0]
            e = math.hypot(ih[1], h[1])
            ratio_rows.append(f"| {s} | {fmt(math.exp(d), math.exp(d) * e)} | "
                              f"{PAPER_RATIO.get(kind, '—')} |")
        for rel, o in col.get("optimised_weights", {}).items():
            lo, hi = o["S_plus_1_interval"]
            weight_rows.append(
                f"| {s} | {rel} | {o['weight']} | {fmt(o['optimum'])} | [{fmt(lo)}, {fmt(hi)}] | "
                f"{fmt(o['bootstrap_sd'])} | {fmt(o['S_min'])} | {fmt(o['paper_value'])} | "
                f"{fmt(o['S_at_paper_value'])} |")
        cc = col.get("closure_constraint")
        if cc and cc.get("note"):
            constraint_notes.append(f"- {s}: {cc['note']}")
    lines.append("")
    if notes:
        lines += ["Steps that did not succeed:", ""] + notes + [""]
    if ratio_rows:
        lines += ["η_0^IH / η_0^H (F1a, exp of the difference of the fitted ln η_0, each with "
                  "its own ν):", "",
                  "| system | η_0^IH/η_0^H | paper |", "|---|---|---|"] + ratio_rows + [""]
    if FIXED_NU:
        lines += ["F1a refitted with ν fixed at 2 (the paper's value) for both the homogeneous "
                  "and the inhomogeneous points (those below φ_J^H, as in F1a_IH, and all of "
                  "them), so that η_0^IH/η_0^H compares curves of one exponent "
                  "(`workflow/scripts/f1a_fixed_nu.py`; with ν free, ln η_0 follows ν):", "",
                  "| system | points H / IH | ln η_0^H | φ_J^H | ln η_0^IH | φ_J^IH | "
                  "η_0^IH/η_0^H | paper |", "|---|---|---|---|---|---|---|---|"]
        for s in FIXED_NU:
            for sel, fx in (("IH φ < φ_J^H", FIXED_NU[s]), ("all IH", FIXED_NU_ALL.get(s))):
                if not fx:
                    continue
                h, i = fx["H"], fx["IH"]
                edge = {k: " (on the densest point)" if fx[k]["at_edge"] else "" for k in ("H", "IH")}
                lines.append(f"| {s} ({sel}) | {fx['n_H']} / {fx['n_IH']} | {fmt(h['c'], h['c_err'])} | "
                             f"{fmt(h['phi_J'], h['phi_J_err'])}{edge['H']} | {fmt(i['c'], i['c_err'])} | "
                             f"{fmt(i['phi_J'], i['phi_J_err'])}{edge['IH']} | "
                             f"{fmt(fx['ratio'], fx['ratio_err'])} | {PAPER_RATIO['spheres']} |")
        lines.append("")
    if weight_rows:
        lines += ["## Optimised weights", "",
                  "Weight of each relation that minimises the Houdayer–Hartmann collapse measure "
                  "S (docs/ANALYSIS.md §4b): F2 `μ^p Θ_s^(2-p)`, F3 `J/(μ^r Θ_s)`, F1b "
                  "`J/Θ_s^s`. Interval: S ≤ S_min + 1; sd: bootstrap over runs.", "",
                  "| system | relation | weight | optimum | S+1 interval | bootstrap sd | S_min | "
                  "paper | S(paper) |", "|---|---|---|---|---|---|---|---|---|"] + weight_rows + [""]
        if constraint_notes:
            lines += ["The predictions with `--weights optimum` use the optimised weights moved, "
                      "where the free optimum would fold the F1b closure, to the nearest (r, s) "
                      "that keeps it invertible (docs/predict.md §9):", ""] + constraint_notes + [""]

    lines += findings(out, systems, sm.params.kinds, runs)

    lines += predictions_section(out, runs, sm.params.weights, list(sm.params.weights_also),
                                 systems)

    lines += seed_spread_section(out, runs)

    lines += ["## Run times", "",
              "Snakemake benchmarks (`benchmarks/`): wall time and CPU time of each simulation. "
              "The machine may be shared: CPU time is the load-independent measure. Snakemake "
              "samples the CPU time every 30 s, so each job's figure misses up to its last 30 s "
              "of work (jobs shorter than that show 0); `/usr/bin/time` around the whole "
              "workflow gives the exact total.", "",
              "| run | wall s | CPU s |", "|---|---|---|"]
    sim = bench_rows(out, "simulate")
    for k, w, c in sim:
        lines.append(f"| {k} | {w:.0f} | {c:.0f} |")
    if sim:
        lines.append(f"| **all simulations** | {sum(x[1] for x in sim):.0f} (sum) | "
                     f"{sum(x[2] for x in sim if math.isfinite(x[2])):.0f} |")
    lines.append("")

    for s in systems:
        path = f"{out}/report/{s}/report.md"
        with open(path) as f:
            body = f.read()
        if body.startswith("# "):  # its title: the section heading below says it
            body = body.partition("\n")[2]
        # the per-system report's figures live in its folder
        body = re.sub(r"\]\(([^)/]+\.(?:png|svg))\)", rf"]({s}/\1)", body)
        body = re.sub(r"^(#+) ", r"#\1 ", body, flags=re.M)
        lines += [f"## System {s}", "", body, ""]
    with open(sm.output[0], "w") as f:
        f.write("\n".join(lines) + "\n")


if "snakemake" in globals():  # run by Snakemake's script: directive (else imported by tests)
    main(snakemake)  # noqa: F821
