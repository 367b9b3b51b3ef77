# profiles -> fit -> collapse -> predict, all through `densus-analyze`. Steady-state windows
# come from the analysis (MSER on P and mu, docs/ANALYSIS.md §1) and are recorded in each
# profile file (t_start, t_end, t_start_method) and in the state-point table.


rule profiles:
    input:
        OUT + "/runs/{system}/{run}.h5",
    output:
        h5=OUT + "/profiles/{system}/{run}.h5",
        csv=OUT + "/profiles/{system}/{run}.csv",
    log:
        OUT + "/logs/profiles/{system}/{run}.log",
    benchmark:
        OUT + "/benchmarks/profiles/{system}/{run}.tsv"
    params:
        # the du window +-delta (SPEC §6) may be set per system: in a small cross-section
        # the paper's 0.1a holds too few neighbours (profiles warns when many have none)
        delta=lambda wc: config["systems"][wc.system].get("delta", ANALYSIS["delta"]),
    resources:
        runtime=30,
    shell:
        "{ANALYZE} profiles {input} -o {output.h5} --csv {output.csv} "
        "--bin-width {ANALYSIS[bin_width]} --delta {params.delta} --source {PROFILE_SOURCE} "
        "> {log} 2>&1"


rule average:
    """The profile of one state point averaged over its seeds (bins of equal width; errors:
    the larger of the propagated block errors and the seed spread, docs/ANALYSIS.md §1b)."""
    input:
        lambda wc: [f"{OUT}/profiles/{k}.h5" for k in POINTS[f"{wc.system}/{wc.run}"]["runs"]],
    output:
        h5=OUT + "/average/{system}/{run}.h5",
        csv=OUT + "/average/{system}/{run}.csv",
    log:
        OUT + "/logs/average/{system}/{run}.log",
    shell:
        "{ANALYZE} profiles {input} -o {output.h5} --csv {output.csv} > {log} 2>&1"


rule fit:
    input:
        lambda wc: profiles_of(wc.system, "homogeneous"),
    output:
        status=OUT + "/fit/{system}.status",
    log:
        OUT + "/logs/fit/{system}.log",
    params:
        prefix=OUT + "/fit/{system}",
    shell:
        "{PYTHON} {SCRIPTS}/try_step.py {output.status} {log} -- "
        "{ANALYZE} fit {input} -o {params.prefix} --phi {ANALYSIS[phi]}"


rule collapse:
    input:
        lambda wc: profiles_of(wc.system, "homogeneous", "inhomogeneous"),
    output:
        status=OUT + "/collapse/{system}.status",
    log:
        OUT + "/logs/collapse/{system}.log",
    benchmark:
        OUT + "/benchmarks/collapse/{system}.tsv"
    params:
        prefix=OUT + "/collapse/{system}",
        kind=lambda wc: config["systems"][wc.system]["particles"],
    shell:
        "{PYTHON} {SCRIPTS}/try_step.py {output.status} {log} -- "
        "{ANALYZE} collapse {input} -o {params.prefix} --system {params.kind} "
        "--bootstrap {ANALYSIS[bootstrap]} --phi {ANALYSIS[phi]}"


def _table(wc):
    r = POINTS[f"{wc.system}/{wc.run}"]
    return [OUT + f"/flows/{wc.system}/{wc.run}.csv"] if "flow_ly" in r else []


def _xi_training(wc):
    """The training (in-sample IH) seed averages that fit the nonlocal closure's xi, when the
    config asks for it (analysis.xi: fit)."""
    return averages_of(wc.system, "inhomogeneous") if str(ANALYSIS.get("xi", 0)) == "fit" else []


def _closure_options(wc, input):
    """predict's closure options from the config: the Theta_s closure (analysis.xi: 0 = the
    paper's local one, a length in a, or fit = fitted on the training runs) and a fixed
    phi_J^IH (analysis.phi_JIH)."""
    xi = ANALYSIS.get("xi", 0)
    opts = f"--xi-fit {' '.join(input.xi_training)}" if str(xi) == "fit" else \
        (f"--xi {xi}" if float(xi) > 0 else "")
    if ANALYSIS.get("phi_JIH") is not None:
        opts += f" --phi-JIH {ANALYSIS['phi_JIH']}"
    return opts


def _predict_shell(weights):
    """One prediction, compared with the seed-averaged profile; the two predict rules differ
    only in the weights and where they write."""
    return (
        "if grep -q '^ok' {input.collapse}; then "
        "{PYTHON} {SCRIPTS}/try_step.py {output.status} {log} -- "
        "{ANALYZE} predict --relations {params.relations} --measured {input.measured} "
        "{params.table} $( [ -n '{params.ly}' ] && echo --Ly {params.ly} ) "
        "$( [ -n '{params.nbins}' ] && echo --nbins {params.nbins} ) "
        f"--weights {weights} --closure {{ANALYSIS[closure]}} --phi {{ANALYSIS[phi]}} "
        "{params.closure} -o {params.prefix}; "
        "else echo 'failed: no scaling relations (collapse failed)' > {output.status}; "
        "echo 'collapse failed, see its status' > {log}; fi")


rule predict:
    """Prediction of a state point's profiles from its imposed U(y) alone; compared with its
    profile averaged over the seeds."""
    input:
        collapse=OUT + "/collapse/{system}.status",
        measured=OUT + "/average/{system}/{run}.h5",
        table=_table,
        xi_training=_xi_training,
    output:
        status=OUT + "/predict/{system}/{run}.status",
    log:
        OUT + "/logs/predict/{system}/{run}.log",
    params:
        prefix=OUT + "/predict/{system}/{run}",
        relations=OUT + "/collapse/{system}.h5",
        table=lambda wc, input: f"--table {input.table[0]}" if input.table else "",
        ly=lambda wc: POINTS[f"{wc.system}/{wc.run}"].get("flow_ly", ""),
        # predict_nbins (config, per unseen run): solve and compare on coarser bins
        nbins=lambda wc: POINTS[f"{wc.system}/{wc.run}"].get("predict_nbins") or "",
        closure=_closure_options,
    shell:
        _predict_shell("{ANALYSIS[weights]}")

rule predict_weights:
    """The same prediction with another weight set (config analysis.weights_also, e.g.
    optimum), for the report's comparison of the two."""
    wildcard_constraints:
        weights="paper|optimum|optimum-free",
    input:
        collapse=OUT + "/collapse/{system}.status",
        measured=OUT + "/average/{system}/{run}.h5",
        table=_table,
        xi_training=_xi_training,
    output:
        status=OUT + "/predict_weights/{weights}/{system}/{run}.status",
    log:
        OUT + "/logs/predict_weights/{weights}/{system}/{run}.log",
    params:
        prefix=OUT + "/predict_weights/{weights}/{system}/{run}",
        relations=OUT + "/collapse/{system}.h5",
        table=lambda wc, input: f"--table {input.table[0]}" if input.table else "",
        ly=lambda wc: POINTS[f"{wc.system}/{wc.run}"].get("flow_ly", ""),
        nbins=lambda wc: POINTS[f"{wc.system}/{wc.run}"].get("predict_nbins") or "",
        closure=_closure_options,
    shell:
        _predict_shell("{wildcards.weights}")
