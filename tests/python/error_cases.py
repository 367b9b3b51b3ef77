"""The table of bad inputs (docs/ERRORS.md is generated from it by tools/errors_table.py).

Each case: an id, where (`shear.py`, `kolmogorov.py`, `densus-analyze` or `python`), the
arguments (for `python`: a statement run after `import densus; from densus import scenes`)
and the exact last line of stderr (python: "ExceptionType: message"). Command-line cases
run in a scratch folder holding the files made by `make_fixtures` (good.h5 is a finished
run), so the messages carry no machine-specific paths.
"""

CASES = [
    # ---- scene scripts: values out of range, non-finite numbers, wrong types ----
    ("phi_too_large", "shear.py", ["--phi", "0.75", "--n", "50"],
     "shear.py: error: phi = 0.75 is invalid: must be in (0, 0.635000] (the packer's reach "
     "for bidisperse spheres)"),
    ("phi_negative", "shear.py", ["--phi", "-0.1", "--n", "50"],
     "shear.py: error: phi = -0.1 is invalid: must be in (0, 0.635000] (the packer's reach "
     "for bidisperse spheres)"),
    ("phi_nan", "shear.py", ["--phi", "nan", "--n", "50"],
     "shear.py: error: phi = nan is invalid: must be in (0, 0.635000] (the packer's reach "
     "for bidisperse spheres)"),
    ("phi_not_a_number", "shear.py", ["--phi", "abc"],
     "shear.py: error: argument --phi: invalid float value: 'abc'"),
    ("mu_p_negative", "shear.py", ["--mu-p", "-1", "--n", "50"],
     "shear.py: error: mu_p = -1.0 is invalid: must be a finite number >= 0"),
    ("mu_p_infinite", "shear.py", ["--mu-p", "inf", "--n", "50"],
     "shear.py: error: mu_p = inf is invalid: must be a finite number >= 0"),
    ("shear_rate_zero", "shear.py", ["--shear-rate", "0", "--n", "50"],
     "shear.py: error: shear_rate = 0.0 is invalid: must be a finite number > 0"),
    ("shear_rate_nan", "shear.py", ["--shear-rate", "nan", "--n", "50"],
     "shear.py: error: shear_rate = nan is invalid: must be a finite number > 0"),
    ("n_zero", "shear.py", ["--n", "0"], None),
    ("n_not_integer", "shear.py", ["--n", "2.5"],
     "shear.py: error: argument --n: invalid int value: '2.5'"),
    ("n_and_box", "shear.py", ["--n", "100", "--box", "10", "10", "10"],
     "shear.py: error: argument --box: not allowed with argument --n"),
    ("strain_zero", "shear.py", ["--strain", "0", "--n", "50"],
     "shear.py: error: strain = 0.0 is invalid: must be a finite number > 0"),
    ("strain_infinite", "shear.py", ["--strain", "inf", "--n", "50"],
     "shear.py: error: strain = inf is invalid: must be a finite number > 0"),
    ("dt_negative", "shear.py", ["--dt", "-1", "--n", "50"], None),
    ("dt_nan", "shear.py", ["--dt", "nan", "--n", "50"], None),
    ("snapshot_every_zero", "shear.py", ["--snapshot-every", "0", "--n", "50"], None),
    ("checkpoint_every_negative", "shear.py", ["--checkpoint-every", "-5", "--n", "50"], None),
    ("threads_negative", "shear.py", ["--threads", "-2", "--n", "50"], None),
    ("sort_every_negative", "shear.py", ["--sort-every", "-1", "--n", "50"], None),
    ("rods_aspect_ratio", "shear.py", ["--rods", "--aspect-ratio", "0.7", "--n", "20"], None),
    ("box_negative", "shear.py", ["--box", "10", "-10", "10"], None),
    ("unknown_option", "shear.py", ["--frobnicate"],
     "shear.py: error: unrecognized arguments: --frobnicate"),
    ("kappa_negative", "kolmogorov.py", ["--kappa", "-1", "--box", "8", "16", "8"], None),
    ("kappa_nan", "kolmogorov.py", ["--kappa", "nan", "--box", "8", "16", "8"], None),
    ("profile_missing", "kolmogorov.py", ["--profile", "missing.txt", "--box", "8", "16", "8"],
     "kolmogorov.py: error: --profile missing.txt: cannot read it (No such file or directory)"),
    ("profile_not_numbers", "kolmogorov.py", ["--profile", "words.txt", "--box", "8", "16", "8"],
     "kolmogorov.py: error: --profile words.txt, line 2: 'fast' is not a number"),
    ("walls_unknown", "kolmogorov.py", ["--walls", "pipe"],
     "kolmogorov.py: error: argument --walls: invalid choice: 'pipe' (choose from 'none', "
     "'couette', 'channel', 'tabulated')"),
    ("walls_tabulated_without_profile", "kolmogorov.py",
     ["--walls", "tabulated", "--box", "8", "16", "8"],
     "kolmogorov.py: error: --profile goes with --walls tabulated (U_x across the gap) or "
     "without --walls (periodic), not with --walls tabulated"),
    ("wall_speed_negative", "kolmogorov.py",
     ["--walls", "couette", "--wall-speed", "-1", "--box", "8", "16", "8"],
     "kolmogorov.py: error: wall_speed = -1.0 is invalid: must be a finite number > 0"),
    ("wall_speed_too_fast", "kolmogorov.py",
     ["--walls", "couette", "--wall-speed", "20", "--box", "8", "16", "8"],
     "kolmogorov.py: error: wall_speed = 20.0 is invalid: must be such that the largest shear "
     "rate 5.26 <= 1 (Stokes number rho gammadot a^2 / eta <= 1: the model is for St << 1, "
     "SPEC §1)"),
    ("u_max_nan", "kolmogorov.py", ["--walls", "channel", "--u-max", "nan", "--box", "8", "16", "8"],
     "kolmogorov.py: error: u_max = nan is invalid: must be a finite number > 0"),
    ("wall_thickness_too_thin", "kolmogorov.py",
     ["--walls", "channel", "--wall-thickness", "1", "--box", "8", "16", "8"],
     "kolmogorov.py: error: wall_thickness = 1.0 is invalid: must be a finite number >= 2.8 "
     "(two large radii)"),
    ("walls_box_too_low", "kolmogorov.py", ["--walls", "couette", "--box", "8", "6", "8"],
     "kolmogorov.py: error: box Ly = 6.0 is invalid: must be > 2 wall_thickness = 8.4 (the gap "
     "is Ly - 2 wall_thickness)"),
    ("gap_negative", "kolmogorov.py", ["--walls", "couette", "--gap", "-3", "--box", "8", "16", "8"],
     "kolmogorov.py: error: gap = -3.0 is invalid: must be a finite number > 0"),
    ("walls_with_profile", "kolmogorov.py",
     ["--walls", "couette", "--profile", "profile.txt", "--box", "8", "16", "8"],
     "kolmogorov.py: error: --profile goes with --walls tabulated (U_x across the gap) or "
     "without --walls (periodic), not with --walls couette"),
    # ---- output path and --resume ----
    ("out_is_directory", "shear.py", ["--n", "50", "--out", "adir"],
     "shear.py: error: --out adir is a directory: give a file name, e.g. adir/run.h5"),
    ("out_under_a_file", "shear.py", ["--n", "50", "--out", "words.txt/run.h5"], None),
    ("resume_other_phi", "shear.py", ["@good", "--phi", "0.45", "--resume", "--out", "good.h5"],
     None),
    ("resume_other_seed", "shear.py", ["@good", "--seed", "9", "--resume", "--out", "good.h5"],
     None),
    ("resume_truncated_checkpoint", "shear.py", ["@good", "--resume", "--out", "cut.h5"], None),
    ("resume_foreign_run_file", "shear.py", ["@good", "--resume", "--out", "foreign.h5"], None),
    ("viscous_number_without_pressure", "shear.py", ["@good", "--viscous-number", "0.01"],
     None),
    ("viscous_number_and_shear_rate", "shear.py",
     ["@good", "--pressure", "1", "--viscous-number", "0.01", "--shear-rate", "0.01"], None),
    ("pressure_in_kolmogorov_flow", "python",
     "s, p, _ = scenes.kolmogorov_scene(phi=0.3, mu_p=0.2, kappa=0.1, box=(8, 16, 8)); "
     "s.set_box_height(17.0)", None),
    # ---- the Python API ----
    ("api_phi_string", "python", "scenes.shear_scene(phi='dense', mu_p=0.2, shear_rate=0.01, n=50)",
     "ValueError: phi = 'dense' is invalid: must be a number"),
    ("api_flow_unknown", "python", "scenes.make_flow('couette', 10.0)",
     "ValueError: flow = 'couette' is invalid: must be one of simple_shear, sinusoidal, tabulated"),
    ("api_packing_phi", "python", "densus.random_packing(phi=0.9, n=50, seed=1)", None),
    ("api_restore_missing", "python",
     "s, p, _ = scenes.shear_scene(phi=0.4, mu_p=0.2, shear_rate=0.01, n=20); "
     "densus.restore_checkpoint(s, p, 'nothing.h5')", None),
    ("api_writer_snapshot_zero", "python",
     "s, p, par = scenes.shear_scene(phi=0.4, mu_p=0.2, shear_rate=0.01, n=20); "
     "densus.H5MDWriter(s, 'w.h5', 0, 1, par)", None),
    ("api_writer_host_walls_with_wall_particles", "python",
     "s, p, par = scenes.couette_scene(phi=0.5, mu_p=0.2, box=[10, 20, 10]); "
     "densus.H5MDWriter(s, 'w.h5', 5, 5, par, host_walls=True)", None),
    ("api_reorder_not_permutation", "python",
     "s, p, _ = scenes.shear_scene(phi=0.4, mu_p=0.2, shear_rate=0.01, n=20); "
     "s.reorder([0] * 20)", None),
    # ---- densus-analyze: missing, foreign and truncated files, bad options ----
    ("analyze_missing_file", "densus-analyze", ["profiles", "missing.h5", "-o", "p.h5"], None),
    ("analyze_not_hdf5", "densus-analyze", ["profiles", "words.txt", "-o", "p.h5"], None),
    ("analyze_foreign_hdf5", "densus-analyze", ["profiles", "foreign.h5", "-o", "p.h5"], None),
    ("analyze_truncated_run", "densus-analyze", ["profiles", "truncated.h5", "-o", "p.h5"], None),
    ("analyze_bad_bin_width", "densus-analyze", ["profiles", "good.h5", "-o", "p.h5",
                                                 "--bin-width", "-1"], None),
    ("analyze_unknown_subcommand", "densus-analyze", ["frobnicate"], None),
    # ---- densus-analyze profiles from in-run sums: options the sums were not made with ----
    ("analyze_sums_delta", "densus-analyze", ["profiles", "good.h5", "-o", "p.h5", "--source",
                                              "sums", "--delta", "0.3"], None),
    ("analyze_sums_bin_width", "densus-analyze", ["profiles", "good.h5", "-o", "p.h5",
                                                  "--source", "sums", "--bin-width", "2"], None),
    # ---- densus-analyze profiles: the average of several runs of one state point ----
    ("analyze_average_same_file", "densus-analyze",
     ["profiles", "good.h5", "good.h5", "-o", "p.h5"], None),
    ("analyze_average_other_state", "densus-analyze",
     ["profiles", "good.h5", "other.h5", "-o", "p.h5"], None),
]

# ---- the sweep: every numeric option at 0, -1, NaN, infinity and an absurd size ----
# Each value that is not legal for the option gets a row (id sweep_<where>_<option>_<value>)
# whose one-line message must name the option; the legal extremes are listed in SWEEP_LEGAL
# (e.g. --mu-p 0, an output interval longer than the run, --bootstrap 0) and left out.
_FLOATS = [("zero", "0"), ("negative", "-1"), ("nan", "nan"), ("inf", "inf"), ("huge", "1e30")]
_INTS = [("zero", "0"), ("negative", "-1"), ("nan", "nan"), ("huge", "1000000000000")]
_SCRIPT_BASE = ["--n", "20", "--phi", "0.3", "--strain", "0.0005", "--quiet", "--threads", "1"]
_KOL_BASE = ["--phi", "0.3", "--box", "8", "16", "8", "--strain", "0.0005", "--quiet",
             "--threads", "1"]
_PREDICT_BASE = ["predict", "--relations", "col.h5", "--kappa", "0.06", "--Ly", "40",
                 "--phi-bar", "0.55", "--bands", "0", "-o", "pr"]
# (where, option, values per option, kind, base arguments, names the message may use)
SWEEP_OPTIONS = [
    ("shear.py", "--phi", 1, _FLOATS, _SCRIPT_BASE, ["phi"]),
    ("shear.py", "--mu-p", 1, _FLOATS, _SCRIPT_BASE, ["mu_p"]),
    ("shear.py", "--aspect-ratio", 1, _FLOATS, ["--rods"] + _SCRIPT_BASE, ["aspect_ratio"]),
    ("shear.py", "--seed", 1, _INTS, _SCRIPT_BASE, ["--seed"]),
    ("shear.py", "--dt", 1, _FLOATS, _SCRIPT_BASE, ["dt"]),
    ("shear.py", "--snapshot-every", 1, _INTS, _SCRIPT_BASE, ["--snapshot-every"]),
    ("shear.py", "--observable-every", 1, _INTS, _SCRIPT_BASE, ["--observable-every"]),
    ("shear.py", "--checkpoint-every", 1, _INTS, _SCRIPT_BASE, ["--checkpoint-every"]),
    ("shear.py", "--profile-every", 1, _INTS, _SCRIPT_BASE, ["--profile-every"]),
    ("shear.py", "--profile-bin-width", 1, _FLOATS, _SCRIPT_BASE,
     ["--profile-bin-width", "profile_bin_width"]),
    ("shear.py", "--profile-delta", 1, _FLOATS, _SCRIPT_BASE, ["--profile-delta", "profile_delta"]),
    ("shear.py", "--threads", 1, _INTS, _SCRIPT_BASE, ["--threads", "threads"]),
    ("shear.py", "--sort-every", 1, _INTS, _SCRIPT_BASE, ["--sort-every"]),
    ("shear.py", "--shear-rate", 1, _FLOATS, _SCRIPT_BASE, ["shear_rate"]),
    ("shear.py", "--pressure", 1, _FLOATS, _SCRIPT_BASE, ["pressure"]),
    ("shear.py", "--viscous-number", 1, _FLOATS, _SCRIPT_BASE + ["--pressure", "1"],
     ["viscous_number"]),
    ("shear.py", "--barostat-strain", 1, _FLOATS, _SCRIPT_BASE + ["--pressure", "1"],
     ["barostat_strain"]),
    ("shear.py", "--n", 1, _INTS, _SCRIPT_BASE, ["--n", "n_particles"]),
    ("shear.py", "--box", 3, _FLOATS, _SCRIPT_BASE, ["--box", "box"]),
    ("shear.py", "--aspect", 3, _FLOATS, _SCRIPT_BASE, ["aspect"]),
    ("shear.py", "--strain", 1, _FLOATS, _SCRIPT_BASE, ["strain"]),
    ("kolmogorov.py", "--kappa", 1, _FLOATS, _KOL_BASE, ["kappa"]),
    ("kolmogorov.py", "--box", 3, _FLOATS, _KOL_BASE, ["--box", "box"]),
    ("kolmogorov.py", "--strain", 1, _FLOATS, _KOL_BASE, ["strain"]),
    ("kolmogorov.py", "--gap", 1, _FLOATS, _KOL_BASE + ["--walls", "couette"], ["gap", "--gap"]),
    ("kolmogorov.py", "--wall-thickness", 1, _FLOATS, _KOL_BASE + ["--walls", "couette"],
     ["wall_thickness"]),
    ("kolmogorov.py", "--wall-speed", 1, _FLOATS, _KOL_BASE + ["--walls", "couette"],
     ["wall_speed"]),
    ("kolmogorov.py", "--u-max", 1, _FLOATS, _KOL_BASE + ["--walls", "channel"], ["u_max"]),
    ("densus-analyze", "--bin-width", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"],
     ["bin_width"]),
    ("densus-analyze", "--delta", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"], ["delta"]),
    ("densus-analyze", "--t-start", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"],
     ["--t-start"]),
    ("densus-analyze", "--t-end", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"], ["--t-end"]),
    ("densus-analyze", "--stride", 1, _INTS, ["profiles", "good.h5", "-o", "p.h5"],
     ["--stride"]),
    ("densus-analyze", "--shear-rate", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"],
     ["--shear-rate"]),
    ("densus-analyze", "--lammps-dt", 1, _FLOATS, ["profiles", "good.h5", "-o", "p.h5"],
     ["--lammps-dt"]),
    ("densus-analyze", "--bootstrap", 1, _INTS, ["collapse", "points.csv", "-o", "c"],
     ["--bootstrap"]),
    ("densus-analyze", "--phi-JH", 1, _FLOATS, ["collapse", "points.csv", "-o", "c"],
     ["--phi-JH"]),
    ("densus-analyze", "--phi-JIH", 1, _FLOATS, ["collapse", "points.csv", "-o", "c"],
     ["--phi-JIH"]),
    ("densus-analyze", "--kappa", 1, _FLOATS, _PREDICT_BASE, ["--kappa"]),
    ("densus-analyze", "--Ly", 1, _FLOATS, _PREDICT_BASE, ["--Ly"]),
    ("densus-analyze", "--nbins", 1, _INTS, _PREDICT_BASE, ["--nbins"]),
    ("densus-analyze", "--phi-bar", 1, _FLOATS, _PREDICT_BASE, ["--phi-bar"]),
    ("densus-analyze", "--drag-length", 1, _FLOATS, _PREDICT_BASE, ["--drag-length"]),
    ("densus-analyze", "--blend-width", 1, _FLOATS, _PREDICT_BASE, ["--blend-width"]),
    ("densus-analyze", "--bands", 1, _INTS, _PREDICT_BASE, ["--bands"]),
    ("densus-analyze", "--xi", 1, _FLOATS, _PREDICT_BASE, ["--xi"]),
    ("densus-analyze", "--phi-JIH", 1, _FLOATS, _PREDICT_BASE, ["--phi-JIH"]),
]
# Legal extremes: friction 0 or practically infinite (no sliding), seed 0, an output interval
# longer than the run (first and last step only), no in-run profile sums, never sorting, a uniformly scaled box
# aspect, the steady-state window from t = 0 or to any time past the end, no bootstrap, no bands,
# any positive LAMMPS time step.
SWEEP_LEGAL = {("shear.py", "--mu-p", "zero"), ("shear.py", "--mu-p", "huge"),
               ("shear.py", "--seed", "zero"), ("shear.py", "--seed", "huge"),
               ("shear.py", "--snapshot-every", "huge"), ("shear.py", "--observable-every", "huge"),
               ("shear.py", "--checkpoint-every", "huge"), ("shear.py", "--sort-every", "zero"),
               ("shear.py", "--profile-every", "zero"), ("shear.py", "--profile-every", "huge"),
               ("shear.py", "--sort-every", "huge"), ("shear.py", "--aspect", "huge"),
               ("densus-analyze", "--t-start", "zero"), ("densus-analyze", "--t-end", "huge"),
               ("densus-analyze", "--bootstrap", "zero"), ("densus-analyze", "--bands", "zero"),
               ("densus-analyze", "--lammps-dt", "huge"),
               ("densus-analyze", "--xi", "zero")}


def _without(base, option, nargs):
    base = list(base)
    if option in base:
        i = base.index(option)
        del base[i:i + 1 + nargs]
    if option == "--box" and "--n" in base:
        i = base.index("--n")
        del base[i:i + 2]
    return base


def _sweep():
    cases, names = [], {}
    for where, option, nargs, values, base, named in SWEEP_OPTIONS:
        for label, value in values:
            if (where, option, label) in SWEEP_LEGAL:
                continue
            cid = "sweep_%s_%s_%s" % (where.split(".")[0].replace("-", "_"),
                                      option.strip("-").replace("-", "_"), label)
            if cid in names:  # the same option of another subcommand: name the subcommand
                cid = "sweep_%s_%s_%s_%s" % (where.split(".")[0].replace("-", "_"), base[0],
                                             option.strip("-").replace("-", "_"), label)
            args = _without(base, option, nargs) + [option] + [value] * nargs
            cases.append((cid, where, args, None))
            names[cid] = named
    return cases, names


def _sweep_legal():
    """The legal extremes as runnable cases (they must succeed)."""
    cases = []
    for where, option, nargs, values, base, _ in SWEEP_OPTIONS:
        for label, value in values:
            if (where, option, label) in SWEEP_LEGAL:
                cases.append(("legal_%s_%s" % (option.strip("-"), label), where,
                              _without(base, option, nargs) + [option] + [value] * nargs, None))
    return cases


SWEEP_CASES, SWEEP_NAMES = _sweep()
SWEEP_LEGAL_CASES = _sweep_legal()
CASES = CASES + SWEEP_CASES

# The run every "@good" case repeats (and which make_fixtures writes as good.h5).
GOOD_RUN = ["--n", "40", "--phi", "0.4", "--strain", "0.002", "--snapshot-every", "20",
            "--checkpoint-every", "20", "--seed", "1", "--quiet", "--threads", "1"]


def make_fixtures(folder):
    """Files the cases refer to."""
    import os
    import shutil

    import h5py
    os.makedirs(os.path.join(folder, "adir"), exist_ok=True)
    with open(os.path.join(folder, "words.txt"), "w") as f:
        f.write("0.1\nfast\n")
    with open(os.path.join(folder, "profile.txt"), "w") as f:
        f.write("0.0\n0.01\n0.0\n-0.01\n")
    rc, _, err = run_shear(GOOD_RUN + ["--out", "good.h5"], folder)
    assert rc == 0, err
    # Another state point (phi 0.45): profiles refuses to average it with good.h5.
    other = [("0.45" if a == "0.4" else a) for a in GOOD_RUN]
    rc, _, err = run_shear(other + ["--out", "other.h5"], folder)
    assert rc == 0, err
    # A checkpoint cut in half, next to a copy of the run.
    shutil.copy(os.path.join(folder, "good.h5"), os.path.join(folder, "cut.h5"))
    ck = open(os.path.join(folder, "good.h5.checkpoint.h5"), "rb").read()
    with open(os.path.join(folder, "cut.h5.checkpoint.h5"), "wb") as f:
        f.write(ck[: len(ck) // 2])
    # An HDF5 file from another program, with a checkpoint of ours beside it.
    with h5py.File(os.path.join(folder, "foreign.h5"), "w") as f:
        f["data"] = [1, 2, 3]
    shutil.copy(os.path.join(folder, "good.h5.checkpoint.h5"),
                os.path.join(folder, "foreign.h5.checkpoint.h5"))
    # Relations for the predict cases: the collapse of the reduced-scale study's spheres
    # (committed state points), without bootstrap.
    points = os.path.join(_root(), "tests", "analysis", "data", "small",
                          "spheres_mup0.2_points.csv")
    shutil.copy(points, os.path.join(folder, "points.csv"))
    rc, _, err = run_case(("fixture", "densus-analyze",
                           ["collapse", "points.csv", "-o", "col", "--bootstrap", "0",
                            "--system", "spheres"], None), folder)
    assert rc == 0, err
    # A run file cut in half (a copy that stopped midway).
    run = open(os.path.join(folder, "good.h5"), "rb").read()
    with open(os.path.join(folder, "truncated.h5"), "wb") as f:
        f.write(run[: len(run) // 2])


def _root():
    import os
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def command(where, args):
    """The command line of a case (scripts through /usr/bin/python3, as the README says)."""
    import os
    import sys
    root = _root()
    build = os.environ.get("DENSUS_BUILD", os.path.join(root, "build"))
    if where == "python":
        code = ("import sys, densus; from densus import scenes\n"
                "try:\n    " + args + "\n"
                "except Exception as e:\n"
                "    print(f'{type(e).__name__}: {e}', file=sys.stderr); sys.exit(2)\n")
        return [sys.executable, "-c", code]
    if where == "densus-analyze":
        return [os.path.join(build, "analysis", "densus-analyze"), *args]
    args = [a for arg in args for a in (GOOD_RUN[:-2] if arg == "@good" else [arg])]
    return [sys.executable, os.path.join(root, "scripts", where), *args]


def run_shear(args, folder):
    """shear.py with `args` in `folder` (for the fixtures)."""
    return run_case(("fixture", "shear.py", args, None), folder)


def run_case(case, folder):
    """Runs one case in `folder`: (exit status, last stderr line, whole stderr)."""
    import os
    import subprocess
    _, where, args, _ = case
    build = os.environ.get("DENSUS_BUILD", os.path.join(_root(), "build"))
    env = dict(os.environ, OMP_NUM_THREADS="1",
               PYTHONPATH=os.path.join(os.path.abspath(build), "python"))
    r = subprocess.run(command(where, args), cwd=folder, capture_output=True, text=True,
                       env=env, timeout=int(os.environ.get("CASE_TIMEOUT", "300")))
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    return r.returncode, (lines[-1] if lines else ""), r.stderr


def outputs_of(case):
    """Output files a case names (-o / --out), which must not be left looking complete."""
    _, where, args, _ = case
    if where == "python":
        return ["w.h5"] if "H5MDWriter" in args else []
    out = []
    for flag in ("--out", "-o"):
        if flag in args:
            out.append(args[args.index(flag) + 1])
    if where != "densus-analyze" and not out:
        out.append("runs/shear.h5" if where == "shear.py" else "runs/kolmogorov.h5")
    return out
