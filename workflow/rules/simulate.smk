# simulate: one scene-script run per entry of RUNS. The script writes into work/ (not a
# declared output, so Snakemake never deletes it); an interrupted run leaves its checkpoint
# there and the rerun continues with --resume. The finished file is hard-linked to runs/.


rule two_harmonic_flow:
    """U_x = kappa1 sin(2 pi y/Ly) + kappa2 sin(4 pi y/Ly), for the engine (--profile) and
    for `densus-analyze predict --table`; one per state point, shared by its seeds."""
    wildcard_constraints:
        run="TH_.*",
    output:
        engine=OUT + "/flows/{system}/{run}.txt",
        table=OUT + "/flows/{system}/{run}.csv",
    params:
        th=lambda wc: POINTS[f"{wc.system}/{wc.run}"]["two_harmonic"],
    shell:
        "{PYTHON} {SCRIPTS}/two_harmonic.py --kappa1 {params.th[kappa1]} "
        "--kappa2 {params.th[kappa2]} --Ly {params.th[ly]} --samples 512 "
        "--engine {output.engine} --table {output.table}"


rule tabulated_flow:
    """A tabulated U(y) file of the config (unseen: profile), resampled for the engine
    (--profile) and for `densus-analyze predict --table`; shared by the point's seeds."""
    wildcard_constraints:
        run="TAB_.*",
    input:
        lambda wc: POINTS[f"{wc.system}/{wc.run}"]["tabulated"]["file"],
    output:
        engine=OUT + "/flows/{system}/{run}.txt",
        table=OUT + "/flows/{system}/{run}.csv",
    params:
        ly=lambda wc: POINTS[f"{wc.system}/{wc.run}"]["tabulated"]["ly"],
    shell:
        "{PYTHON} {SCRIPTS}/tabulated_flow.py --profile {input} --Ly {params.ly} --samples 512 "
        "--engine {output.engine} --table {output.table}"


def _flow_input(wc):
    r = RUNS[f"{wc.system}/{wc.run}"]
    return [OUT + f"/flows/{r['point']}.txt"] if "flow_ly" in r else []


rule simulate:
    input:
        _flow_input,
    output:
        OUT + "/runs/{system}/{run}.h5",
    log:
        OUT + "/logs/simulate/{system}/{run}.log",
    benchmark:
        OUT + "/benchmarks/simulate/{system}/{run}.tsv"
    params:
        script=lambda wc: REPO / "scripts" / RUNS[f"{wc.system}/{wc.run}"]["script"],
        args=lambda wc: RUNS[f"{wc.system}/{wc.run}"]["args"],
        work=OUT + "/work/{system}/{run}.h5",
    threads: ENGINE["threads_per_run"]
    resources:
        mem_mb=lambda wc: 1000 + int(RUNS[f"{wc.system}/{wc.run}"]["members"] // 10),
        runtime=lambda wc: minutes(f"{wc.system}/{wc.run}"),
    shell:
        "mkdir -p $(dirname {params.work}); "
        "if [ -f {params.work}.checkpoint.h5 ] && [ -f {params.work} ]; then resume=--resume; "
        "echo 'simulate: resuming {params.work} from its checkpoint (--resume)' > {log}; "
        "else resume=''; : > {log}; fi; "
        "OMP_NUM_THREADS={threads} DENSUS_PYTHONPATH={PYTHONPATH} {PYTHON} {params.script} "
        "{params.args} --out {params.work} $resume >> {log} 2>&1 && "
        "ln -f {params.work} {output}"
