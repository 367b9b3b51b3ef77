"""Helper scripts of the workflow: exact outputs and failure recording."""
import math
import os
import subprocess
import sys

WF = os.environ.get("DENSUS_WORKFLOW", os.path.join(os.path.dirname(__file__), "..", "..", "workflow"))
SCRIPTS = os.path.join(WF, "scripts")


def run(*args):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True)


def test_two_harmonic_exact(tmp_path):
    eng, tab = tmp_path / "u.txt", tmp_path / "u.csv"
    p = run(os.path.join(SCRIPTS, "two_harmonic.py"), "--kappa1", "0.03", "--kappa2", "-0.01",
            "--Ly", "40", "--samples", "16", "--engine", str(eng), "--table", str(tab))
    assert p.returncode == 0, p.stderr
    us = [float(x) for x in eng.read_text().splitlines() if not x.startswith("#")]
    rows = [r.split(",") for r in tab.read_text().splitlines()[1:]]
    assert len(us) == len(rows) == 16
    for k, (u, (y, ut)) in enumerate(zip(us, rows)):
        yk = k * 40 / 16
        exact = 0.03 * math.sin(2 * math.pi * yk / 40) - 0.01 * math.sin(4 * math.pi * yk / 40)
        assert float(y) == yk and abs(u - exact) < 1e-15 and float(ut) == u


def test_two_harmonic_bad_input(tmp_path):
    p = run(os.path.join(SCRIPTS, "two_harmonic.py"), "--kappa1", "1", "--kappa2", "1", "--Ly",
            "-1", "--engine", str(tmp_path / "a"), "--table", str(tmp_path / "b"))
    assert p.returncode == 2 and "--Ly = -1.0 is invalid: must be > 0" in p.stderr
    assert "Traceback" not in p.stderr


def test_tabulated_flow_resamples_periodically(tmp_path):
    # a triangle wave given at 4 points of Ly = 8, resampled at 16: linear between them and
    # across the period's end
    src, eng, tab = tmp_path / "src.csv", tmp_path / "u.txt", tmp_path / "u.csv"
    src.write_text("y,U\n1,1\n3,0\n5,-1\n7,0\n")
    p = run(os.path.join(SCRIPTS, "tabulated_flow.py"), "--profile", str(src), "--Ly", "8",
            "--samples", "16", "--engine", str(eng), "--table", str(tab))
    assert p.returncode == 0, p.stderr
    us = [float(x) for x in eng.read_text().splitlines() if not x.startswith("#")]
    assert len(us) == 16
    exact = lambda y: abs(((y - 1) % 8) - 4) / 2 - 1  # 1 at y=1, -1 at y=5
    for k, u in enumerate(us):
        assert abs(u - exact(k * 0.5)) < 1e-12, (k, u)
    assert "max |dU/dy| = 0.5" in p.stdout


def test_tabulated_flow_bad_input(tmp_path):
    src = tmp_path / "src.csv"
    src.write_text("y,U\n0,0\n2,1\n1,0\n3,1\n")
    p = run(os.path.join(SCRIPTS, "tabulated_flow.py"), "--profile", str(src), "--Ly", "8",
            "--engine", str(tmp_path / "a"), "--table", str(tmp_path / "b"))
    assert p.returncode == 2 and "y must increase strictly" in p.stderr
    assert "Traceback" not in p.stderr


def test_try_step_records_failure(tmp_path):
    st, log = tmp_path / "x.status", tmp_path / "x.log"
    p = run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(log), "--", sys.executable, "-c",
            "import sys; print('some output'); sys.exit('densus-analyze: error: no root')")
    assert p.returncode == 0
    assert st.read_text() == "failed (exit 1): densus-analyze: error: no root\n"
    assert "some output" in log.read_text()


def test_try_step_records_success(tmp_path):
    st, log = tmp_path / "x.status", tmp_path / "x.log"
    p = run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(log), "--", sys.executable, "-c", "pass")
    assert p.returncode == 0 and st.read_text() == "ok\n"


def test_try_step_missing_program(tmp_path):
    st = tmp_path / "x.status"
    run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(tmp_path / "l"), "--", "/nonexistent/x")
    assert st.read_text().startswith("failed (exit 127)")


def _f1a_module():
    sys.path.insert(0, SCRIPTS)
    import f1a_fixed_nu
    return f1a_fixed_nu


def _collapse_file(path, h, ih):
    """A collapse file whose /points follow mu/J = eta_0 (phi_J - phi)^-2 exactly (mu = 1)."""
    import h5py
    import numpy as np
    rows = [(phi, 1, e0, pj) for phi, e0, pj in h] + [(phi, 0, e0, pj) for phi, e0, pj in ih]
    phi = np.array([r[0] for r in rows])
    J = np.array([(r[3] - r[0]) ** 2 / r[2] for r in rows])
    with h5py.File(path, "w") as f:
        f.attrs["phi_JH"] = 0.6
        g = f.create_group("points")
        for k, v in dict(phi=phi, J=J, J_err=0.05 * J, mu=np.ones_like(J), mu_err=np.full_like(J, 0.05),
                         homogeneous=np.array([r[1] for r in rows], dtype=np.int8)).items():
            g[k] = v


def test_f1a_fixed_nu_exact(tmp_path):
    """Exact power laws give back eta_0, phi_J and the ratio; IH points above phi_J^H are
    left out unless all_ih (they lie on a different curve here, so the two fits differ)."""
    m = _f1a_module()
    h = [(x, 0.05, 0.61) for x in (0.50, 0.53, 0.55, 0.57, 0.59)]
    ih = [(x, 0.125, 0.64) for x in (0.48, 0.52, 0.55, 0.58, 0.595)]
    above = [(x, 0.3, 0.70) for x in (0.61, 0.62, 0.63)]
    path = tmp_path / "c.h5"
    _collapse_file(path, h, ih + above)
    r = m.ratio_fixed_nu(str(path), nu=2.0)
    assert r["n_H"] == 5 and r["n_IH"] == 5
    assert abs(r["H"]["phi_J"] - 0.61) < 1e-7 and abs(r["IH"]["phi_J"] - 0.64) < 1e-7
    assert abs(math.exp(r["H"]["c"]) - 0.05) < 1e-7 and abs(r["ratio"] - 2.5) < 1e-6
    assert r["H"]["chi2"] < 1e-12 and not r["H"]["at_edge"] and not r["IH"]["at_edge"]
    a = m.ratio_fixed_nu(str(path), nu=2.0, all_ih=True)
    assert a["n_IH"] == 8 and a["IH"]["chi2"] > 1  # the three points off the curve count now


def test_f1a_fixed_nu_errors_and_edge():
    """The curvature errors match the linear-regression error of ln eta_0 at known phi_J; a
    jamming point driven onto the densest point is flagged; fewer than 3 points: no fit."""
    import numpy as np
    m = _f1a_module()
    phi = np.array([0.50, 0.53, 0.55, 0.57, 0.59])
    y = np.log(0.05) - 2 * np.log(0.61 - phi)
    f = m.fit_fixed_nu(phi, y, np.full(5, 0.1), 2.0)
    # linearised least squares: cov = sigma^2 (A^T A)^-1, A = [dy/dc, dy/dphi_J] = [1, -2/(phi_J - phi)]
    A = np.column_stack([np.ones(5), -2 / (0.61 - phi)])
    cov = 0.1**2 * np.linalg.inv(A.T @ A)
    assert abs(f["phi_J"] - 0.61) < 1e-8
    assert abs(f["c_err"] / math.sqrt(cov[0, 0]) - 1) < 1e-3
    assert abs(f["phi_J_err"] / math.sqrt(cov[1, 1]) - 1) < 1e-3
    # y rising faster than any (phi_J - phi)^-2 allows near the densest point: phi_J -> max(phi)
    f = m.fit_fixed_nu(phi, np.log(0.05) - 6 * np.log(0.6 - phi), np.full(5, 0.1), 2.0)
    assert f["at_edge"]
    assert m.fit_fixed_nu(phi[:2], y[:2], np.full(2, 0.1), 2.0) is None


def test_figures_profiles_span_the_series():
    """The report draws three profile files: lowest, middle and highest phi_bar come first."""
    sys.path.insert(0, SCRIPTS)
    import figures
    paths = [f"p/IH_phi{x}.h5" for x in ("0.550", "0.500", "0.600", "0.590")] + ["p/KOL_a.h5"]
    assert figures.spanning_first(paths)[:3] == ["p/IH_phi0.500.h5", "p/IH_phi0.590.h5",
                                                 "p/IH_phi0.600.h5"]
    assert sorted(figures.spanning_first(paths)) == sorted(paths)
    assert figures.spanning_first(["p/IH_phi0.56.h5", "p/TH_b.h5"]) == ["p/IH_phi0.56.h5", "p/TH_b.h5"]


def test_study_report_fitted_values_without_error():
    """A fitted parameter whose error is missing (held or unresolved, JSON null) reads as
    (value, NaN): its tests say 'not resolved' and its sigmas 'unknown' instead of raising."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("study_report",
                                                  os.path.join(SCRIPTS, "study_report.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    v, e = m._value_error({"value": 0.64, "error": None})
    assert v == 0.64 and math.isnan(e)
    assert m._value_error({"value": 0.6, "error": 0.01}) == (0.6, 0.01)
    assert m._value_error(None) is None
    assert math.isnan(m._z(0.1, 0.01, e)) and m._sigmas(m._z(0.1, 0.01, e)) == "σ unknown"
    assert m._z(0.1, 0.0, 0.0) == float("inf")
    assert abs(m._z(0.1, 0.03, 0.04) - 2.0) < 1e-12
    assert not (0 < e <= 0.03)  # "resolved" is false for an unknown error


def _study_report():
    import importlib.util
    spec = importlib.util.spec_from_file_location("study_report",
                                                  os.path.join(SCRIPTS, "study_report.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


# predict's text as it is now (fraction, counts, error-bar counts) and as older versions wrote it
BAND_NOW = ("  measured bins inside the band (fraction of values; nominal 0.68): phi 0.75 (30/40; "
            "36 with error bars), J 0.95 (38/40; 40 with error bars), mu 1 (40/40; 40 with error "
            "bars), Theta_s 0.65 (26/40; 29 with error bars); P inside\n")
BAND_OLD = "  measured bins inside the band: phi 30/40, J 38/40, mu 40/40, Theta_s 26/40; P outside\n"


def test_study_report_band_coverage_reads_predict_text():
    """The band column reads predict's text (it showed '—' for every row when predict began to
    print the fraction before the counts) and flags a band that holds every bin."""
    m = _study_report()
    cov = m.band_coverage(BAND_NOW)
    assert cov["phi"] == (0.75, 30, 40) and cov["J"] == (0.95, 38, 40)
    assert cov["mu"] == (1.0, 40, 40) and cov["Theta_s"] == (0.65, 26, 40)
    assert cov["P"] == "inside"
    text = m.coverage_text(cov)
    assert text == "φ 0.75, J 0.95, μ 1.00 **too wide**, Θ_s 0.65, P inside"
    old = m.band_coverage(BAND_OLD)
    assert old["Theta_s"] == (0.65, 26, 40) and old["P"] == "outside"
    assert m.band_coverage("no band here\n") == {} and m.coverage_text({}) == "—"


def _prediction_files(tmp_path, txt):
    """One finished prediction (status, text, h5 with predicted and measured bins)."""
    import h5py
    import numpy as np
    d = tmp_path / "predict" / "sys"
    d.mkdir(parents=True)
    (d / "KOL_a.status").write_text("ok\n")
    (d / "KOL_a.txt").write_text(txt)
    with h5py.File(d / "KOL_a.h5", "w") as f:
        f.attrs["P"] = 0.4
        g, m = f.create_group("prediction"), f.create_group("measured")
        m.attrs["P"] = 0.5
        f.create_group("bands").attrs.update({"P_lo": 0.3, "P_hi": 0.55})
        y = np.linspace(0.5, 3.5, 4)
        for q, v in (("phi", 0.6), ("J", 1e-3), ("mu", -0.4), ("Theta_s", 1e-2)):
            g[q] = np.full(4, v) * (1 + 0.1 * y)
            m[q] = np.full(4, v)
            m[q + "_err"] = np.full(4, 0.05 * abs(v))
        m["y"] = y
    return d


PRED_TXT = ("prediction: sinusoidal flow\n  P = 0.4, max |residual| = 1e-12\n"
            "  calibrated closure parameters (value +- one sd from the calibration's covariance):\n"
            "    F1b: ln_A0 = 0.708976 +- 0.0669, phi_J^IH = 0.667565 +- 0.00157\n"
            "    F2: ln_F2(J_hi) = -3.39919 +- 0.0446, alpha_1 = 0.990431 +- 0.0128\n"
            "  68 % band from 40 of 40 draws: P in [0.3, 0.55]\n"
            "  against m.h5 (measured P = 0.5, P error -20 %): RMS absolute error phi 0.0103; "
            "RMS relative error phi 0.0169, J 0.96, mu 0.105, Theta_s 1.2\n" + BAND_NOW)


def test_study_report_prediction_errors_parameters_and_parity(tmp_path):
    """One prediction read back: absolute phi RMS (the table's), P ratio, coverage, the
    calibrated parameters with errors; the parity figure drawn from the h5 file, and the
    prediction section's one table of errors with its parameter table."""
    m = _study_report()
    _prediction_files(tmp_path, PRED_TXT)
    st, err = m.prediction(str(tmp_path), "sys/KOL_a")
    assert st == "ok"
    assert err["phi_abs"] == 0.0103 and err["phi"] == 0.0169 and abs(err["P_ratio"] - 0.8) < 1e-12
    assert err["closure"]["F1b"]["phi_J^IH"] == (0.667565, 0.00157)
    assert err["closure"]["F2"]["ln_F2(J_hi)"] == (-3.39919, 0.0446)
    d = m.read_prediction(str(tmp_path / "predict" / "sys" / "KOL_a.h5"))
    assert d["P_band"] == (0.3, 0.55) and (d["mu"] > 0).all() and (d["mu_meas"] > 0).all()
    runs = {"sys/KOL_a": {"role": "unseen", "phi": 0.595, "args": "--kappa 0.045"},
            "sys/H_b": {"role": "homogeneous", "phi": 0.5}}
    stem = str(tmp_path / "report" / "sys" / "parity")
    assert m.parity_figure(str(tmp_path), "sys", runs, "predict", stem) == [("unseen", "sys/KOL_a")]
    assert os.path.getsize(stem + ".png") > 10000 and os.path.getsize(stem + ".svg") > 10000
    text = "\n".join(m.predictions_section(str(tmp_path), runs, systems=["sys"]))
    assert "| sys | KOL_a | held out | Kolmogorov κ 0.045 | 0.595 | ok | 0.8 | 0.0103 | 0.96 |" in text
    assert "μ 1.00 **too wide**" in text and "Bands too wide" in text
    assert "(sys/parity.png)" in text
    assert "| `F1b` | phi_J^IH | — | 0.6676 ± 0.0016 | — |" in text


def test_study_report_paper_column_of_mu_j():
    """mu_J's paper entry is the paper's statement on mu_J, not the one on phi_J^H."""
    m = _study_report()
    mu = m.param_rows("spheres", "s", {"mu_J": {"mu_J": {"value": 0.33, "error": 0.01}}}, "fit")[0]
    phi = m.param_rows("spheres", "s", {"phi_J": {"phi_J^H": {"value": 0.63, "error": 0.002}}},
                       "fit")[0]
    assert mu.split("|")[-2] != phi.split("|")[-2]
    assert "falls with μ_p" not in mu and "μ_p" in mu
    assert "falls with μ_p" in phi


def test_study_report_wall_bounded_runs(tmp_path):
    """A wall-bounded held-out run in the report: its flow in words, the prediction's errors
    away from the walls (all bins in brackets) and its wall stresses predicted (measured), the
    momentum balance's verdict and z, the balance figure copied beside the report."""
    import h5py
    m = _study_report()
    key = "sys/CH_phi0.550_u0.030_H11.6"
    pred = tmp_path / "predict" / "sys"
    pred.mkdir(parents=True)
    (pred / "CH_phi0.550_u0.030_H11.6.status").write_text("ok\n")
    with h5py.File(pred / "CH_phi0.550_u0.030_H11.6.h5", "w") as f:
        w = f.create_group("walls")
        w.attrs.update({"rms_abs_phi_core": 0.012, "rms_rel_J_core": 0.31, "rms_rel_mu_core": 0.2,
                        "rms_rel_Theta_s_core": 0.4, "wall_stress_bottom": 0.05,
                        "wall_stress_top": 0.06, "measured_wall_stress_bottom": 0.045,
                        "measured_wall_stress_top": 0.07, "flow": "channel"})
        f.create_group("measured").attrs.update({"rms_abs_phi": 0.03, "rms_rel_J": 0.5,
                                                 "rms_rel_mu": 0.25, "rms_rel_Theta_s": 0.6})
    bal = tmp_path / "balance" / "sys"
    bal.mkdir(parents=True)
    (bal / "CH_phi0.550_u0.030_H11.6.status").write_text("ok\n")
    (bal / "CH_phi0.550_u0.030_H11.6.json").write_text(
        '{"avg.h5": {"closes": 0, "z_bottom": -3.5, "z_top": 0.25, "z_drag": 1.0, "max_z": 3}}')
    (bal / "CH_phi0.550_u0.030_H11.6.png").write_bytes(b"png")
    walls = {"flow": "channel", "gap": 11.6, "u_max": 0.03, "wall_speed": None}
    runs = {key: {"role": "unseen", "phi": 0.55, "walls": walls},
            "sys/KOL_a": {"role": "unseen", "phi": 0.57, "args": "--kappa 0.02"}}
    assert m.flow_of(runs[key]) == "channel between walls, u_max 0.03, gap 11.6"
    text = "\n".join(m.predictions_section(str(tmp_path), runs, systems=["sys"]))
    assert "### Wall-bounded runs" in text
    assert ("| sys | CH_phi0.550_u0.030_H11.6 | channel between walls, u_max 0.03, gap 11.6 | "
            "0.55 | ok | φ 0.012 (0.03), J 0.31 (0.5), μ 0.2 (0.25), Θ_s 0.4 (0.6) | 0.05 (0.045) "
            "| 0.06 (0.07) | **does not close**: z -3.50 bottom, +0.25 top, +1.00 drag (|z| ≤ 3) |"
            ) in text, text
    assert "(sys/balance_CH_phi0.550_u0.030_H11.6.png)" in text
    assert (tmp_path / "report" / "sys" / "balance_CH_phi0.550_u0.030_H11.6.png").exists()
    # the balance step failed: its status stands in the table
    (bal / "CH_phi0.550_u0.030_H11.6.status").write_text("failed (exit 2): no interior bins\n")
    text = "\n".join(m._wall_report().walls_section(str(tmp_path), runs))
    assert "| failed (exit 2): no interior bins |" in text
    couette = {"flow": "couette", "gap": 20, "wall_speed": 0.02, "u_max": None}
    assert m.flow_of({"walls": couette}) == "plane Couette between walls at ∓0.02, gap 20"
