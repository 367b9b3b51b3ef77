# figures -> report: `densus-analyze report` draws every figure of one system (profiles, laws
# with the inhomogeneous points, collapses with master curves, S scans, predictions); the last
# rule writes the study's report.md around them: state points, steady-state windows, fitted
# parameters next to the paper's, one table of prediction errors with the coverage of the 68 %
# bands, a parity figure per system (report/<system>/parity.png), the calibrated closure's
# parameters, run times.


def _results(system):
    return dict(
        fit=OUT + f"/fit/{system}.status",
        collapse=OUT + f"/collapse/{system}.status",
        predictions=[OUT + f"/predict/{k}.status" for k in points_of(system, "unseen", "inhomogeneous")],
        profiles=averages_of(system, "inhomogeneous", "unseen"),
    )


rule figures:
    input:
        unpack(lambda wc: _results(wc.system)),
    output:
        OUT + "/report/{system}/report.md",
    log:
        OUT + "/logs/figures/{system}.log",
    params:
        title=lambda wc: f"{wc.system}",
    shell:
        "{PYTHON} {SCRIPTS}/figures.py --analyze {ANALYZE} --title '{params.title}' "
        "--fit {input.fit} --collapse {input.collapse} --predictions {input.predictions} "
        "--profiles {input.profiles} -o $(dirname {output}) > {log} 2>&1"


rule state_points:
    input:
        [f"{OUT}/profiles/{k}.h5" for k in RUNS],
    output:
        points=OUT + "/report/state_points.csv",
        windows=OUT + "/report/steady_state.csv",
    params:
        runs=lambda wc: " ".join(f"{k}:{r['role']}" for k, r in RUNS.items()),
    shell:
        "{PYTHON} {SCRIPTS}/state_points.py --root {OUT}/profiles --runs {params.runs} "
        "--points {output.points} --windows {output.windows}"


rule report:
    input:
        figures=[f"{OUT}/report/{s}/report.md" for s in config["systems"]],
        # predictions with the other weight sets (analysis.weights_also), for comparison
        other_weights=[f"{OUT}/predict_weights/{w}/{k}.status"
                       for w in ANALYSIS.get("weights_also", [])
                       for s in config["systems"] for k in points_of(s, "unseen", "inhomogeneous")],
        points=OUT + "/report/state_points.csv",
        windows=OUT + "/report/steady_state.csv",
        # the wall-bounded points' momentum balance against their walls
        balances=[f"{OUT}/balance/{k}.status" for s in config["systems"]
                  for k in wall_points_of(s)],
    output:
        OUT + "/report/report.md",
    params:
        out=OUT,
        runs=RUNS,
        points=POINTS,
        seeds=SEEDS,
        weights=ANALYSIS["weights"],
        weights_also=ANALYSIS.get("weights_also", []),
        systems=list(config["systems"]),
        kinds={s: v["particles"] for s, v in config["systems"].items()},
        name=config["name"],
        description=config.get("description", ""),
        configfile=(workflow.overwrite_configfiles or ["workflow/config/<name>.yaml"])[0],
    script:
        "../scripts/study_report.py"
