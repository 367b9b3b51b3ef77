#!/usr/bin/python3
"""Writes docs/ERRORS.md: runs every bad-input case of tests/python/error_cases.py and records
the exact message each gets (tests/python/test_errors_table.py checks the table stays true).

    /usr/bin/python3 tools/errors_table.py      # after a build (bash tools/setup.sh)
"""
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "python"))
import error_cases as ec  # noqa: E402

HEADER = """# Bad input: what densus says

Every row was run by `tools/errors_table.py` (which wrote this file) and is run again by
`tests/python/test_errors_table.py`: the command exits with status 2 (the Python API rows
raise the exception shown), stderr ends with exactly the message shown, there is no Python
traceback, and no output file is left looking complete (a run file carries
`run_status = "complete"` only after its last step). The commands run in a folder holding
`good.h5` (a finished 40-particle run: `scripts/shear.py {good}`), its checkpoint,
`other.h5` (the same run at phi 0.45: another state point), `cut.h5` (a copy whose
checkpoint is cut in half), `foreign.h5` (an HDF5 file of another program, with a densus
checkpoint beside it), `truncated.h5` (the first half of good.h5), `words.txt` (`0.1`,
`fast`) and a folder `adir`.

Scripts run as `/usr/bin/python3 scripts/NAME ARGS`; `@good` stands for the options of
good.h5. Python rows run after `import densus; from densus import scenes`.

| # | where | input | message (last line of stderr) |
|---|---|---|---|
"""


# Refusals this tool cannot run in its folder (they need a workflow config or a study's collapse);
# each is checked by the test named with it.
FOOTER = """
## Refused elsewhere (checked by the tests named)

| where | input | message | test |
|---|---|---|---|
| workflow config | `engine: {seed: 1, seeds: [1, 2]}` | `ValueError: engine: give seeds (a list) or seed (one), not both` | ctest `workflow_seed_and_seeds` |
| `densus-analyze predict` | a closure whose J has a minimum above phi_bar (results/small, spheres mu_p 0.2, two-harmonic run, the relations' own optimised weights: `--weights optimum-free`) | `... above phi_bar the closure's J has a minimum, 0.000123, at phi = 0.691 and rises beyond it to 0.01 at phi = 0.708 (its range ends at 0.714): no state it allows gives the bins next to the stagnation planes a smaller J, and this flow needs one (allowed: flows whose slowest bins need J above 0.000123: a smaller phi_bar or kappa; or other --weights); the F1b closure folds at the F2 break J_hi = 0.01 (p am + q at = 0.873 lies between alpha_1 = 1.07 and alpha_2 = 0.649), so its J cannot cross that break ...` | ctest `analysis_cli_predict_small_seeds_two_harmonic_optimum` |
| `densus-analyze predict` | F3's jamming point at F1b's with F2's slopes above the closure's coefficient (no fold), J rising towards it | `...; the cause: F3's jamming point (...) lies at F1b's (...), so mu stays finite where J/Theta_s -> 0, and with F2's slopes above the closure's coefficient J rises towards it (a shared jamming point needs F2's lowest slope below that coefficient, as the paper's alpha_3 = 0.55 < q = 0.6; ...): add dense runs with J below J_lo, or try the other --weights` | (appended to the message above) |
| `densus-analyze predict` | the continuation stalls with the bins beside the stagnation planes at the jamming end (results/small one seed, two-harmonic run, optimised weights) | `...; the continuation in the stress-gradient term stopped at lambda = 0.97 with the bins at y = 8.5, 31.5 at the dense end of the closure's range (phi = 0.711, J = 1.2e-33): J and mu vanish there already, and the balance needs a smaller stress jump across the stagnation planes than the closure's mu beside them allows (the continuation cannot pass it); allowed are a weaker stress gradient (a smaller kappa or phi_bar) or coarser bins` | `PredictSmall.FoldedClosureIsRefusedWithTheReason` |
| `densus-analyze predict` | no solution on the measured run's bins, one on bins twice as wide (results/small, two-harmonic run, paper weights) | `... on bins twice as wide the balance has a solution (P = 0.247): --nbins 20, compared with the measured profile averaged in pairs` | ctest `analysis_cli_predict_small_seeds_two_harmonic` |
| `densus-analyze predict` | `--nbins 30` with a measured run of 40 bins | `--nbins 30 does not divide the 40 bins of --measured ... (the comparison averages the measured bins in groups)` | ctest `analysis_cli_predict_nbins_not_dividing` |
"""


def main():
    rows = []
    with tempfile.TemporaryDirectory(prefix="densus_errors_") as folder:
        ec.make_fixtures(folder)
        for k, case in enumerate(ec.CASES, 1):
            cid, where, args, expected = case
            rc, last, err = ec.run_case(case, folder)
            bad = []
            if rc != 2:
                bad.append(f"exit {rc}")
            if "Traceback" in err:
                bad.append("traceback")
            if expected is not None and last != expected:
                bad.append(f"expected {expected!r}")
            if bad:
                print(f"{cid}: {', '.join(bad)}: {err.strip()}", file=sys.stderr)
            shown = args if isinstance(args, str) else " ".join(args)
            rows.append(f"| {k} | `{where}` | `{shown}` | `{last}` |  <!-- {cid} -->")
    good = " ".join(ec.GOOD_RUN[:-2])
    with open(os.path.join(ROOT, "docs", "ERRORS.md"), "w") as f:
        f.write(HEADER.format(good=good) + "\n".join(rows) + "\n" + FOOTER)
    print(f"docs/ERRORS.md: {len(rows)} rows")


if __name__ == "__main__":
    sys.exit(main())
