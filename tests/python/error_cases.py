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
    # ---- densus-analyze profiles: the average of several runs of one state point ----
    ("analyze_average_same_file", "densus-analyze",
     ["profiles", "good.h5", "good.h5", "-o", "p.h5"], None),
    ("analyze_average_other_state", "densus-analyze",
     ["profiles", "good.h5", "other.h5", "-o", "p.h5"], None),
]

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
                       env=env, timeout=300)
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
