"""slurm_jobs.py, the SLURM test's judge, on made-up logs in the format Snakemake 7.21 and
jobcomp/filetxt write: it must refuse a job that ran locally, was never submitted, did not
complete, lost its SLURM log, or a cluster job no log names (ctest -L slurm)."""
import os
import subprocess
import sys

import pytest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "slurm_jobs.py")

LOG = """\
[Wed Dec 23 16:58:34 2026]
rule simulate:
    output: results/tiny/runs/s/A.h5
    log: results/tiny/logs/simulate/s/A.log
    jobid: 17
    resources: mem_mb=1010, runtime=6

mkdir -p x; run A
No SLURM account given, trying to guess.
Job 17 has been submitted with SLURM jobid 1 (log: .snakemake/slurm_logs/rule_simulate/1.log)

[Wed Dec 23 16:58:34 2026]
rule profiles:
    input: results/tiny/runs/s/A.h5
    output: results/tiny/profiles/s/A.h5, results/tiny/profiles/s/A.csv
    jobid: 5
    resources: mem_mb=2000, runtime=60

densus-analyze profiles A
Job 5 has been submitted with SLURM jobid 2 (log: .snakemake/slurm_logs/rule_profiles/2.log)
[Wed Dec 23 16:58:40 2026]
localrule all:
    input: results/tiny/report/report.md
    jobid: 0
"""


def comp_line(jobid, state):
    return (f"JobId={jobid} UserId=root(0) GroupId=root(0) Name=snakejob_x JobState={state} "
            "Partition=test TimeLimit=60 NodeList=densus0 ExitCode=0:0 \n")


@pytest.fixture
def case(tmp_path):
    work = tmp_path / "work"
    for d, j in (("rule_simulate", 1), ("rule_profiles", 2)):
        (work / ".snakemake/slurm_logs" / d).mkdir(parents=True)
        (work / ".snakemake/slurm_logs" / d / f"{j}.log").write_text("ok\n")
    log = tmp_path / "run1.log"
    log.write_text(LOG)
    comp = tmp_path / "jobcomp.txt"
    comp.write_text(comp_line(1, "COMPLETED") + comp_line(2, "COMPLETED"))
    return tmp_path, work, log, comp


def check(work, comp, *logs, cancelled=None):
    cmd = [sys.executable, SCRIPT, "check", "--jobcomp", str(comp), "--workdir", str(work)]
    if cancelled:
        cmd += ["--cancelled", cancelled]
    r = subprocess.run(cmd + [str(x) for x in logs], capture_output=True, text=True)
    return r.returncode, r.stdout


def test_all_on_slurm(case):
    _, work, log, comp = case
    rc, out = check(work, comp, log)
    assert rc == 0, out
    assert "2 jobs in 1 runs, each a SLURM job (1..2)" in out


def test_id_of_output(case):
    _, _, log, _ = case
    r = subprocess.run([sys.executable, SCRIPT, "id", str(log), "results/tiny/profiles/s/A.csv"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "2"
    r = subprocess.run([sys.executable, SCRIPT, "id", str(log), "results/tiny/runs/s/B.h5"],
                       capture_output=True, text=True)
    assert r.returncode == 1


def test_local_job_refused(case):
    _, work, log, comp = case
    log.write_text(LOG.replace("rule profiles:", "localrule profiles:"))
    rc, out = check(work, comp, log)
    assert rc == 1 and "job 5 (profiles) ran locally" in out


def test_unsubmitted_job_refused(case):
    _, work, log, comp = case
    log.write_text(LOG.replace("Job 5 has been submitted with SLURM jobid 2", "Job 5 ran"))
    rc, out = check(work, comp, log)
    assert rc == 1 and "job 5 (profiles) has no SLURM submission" in out


def test_failed_or_unrecorded_job_refused(case):
    _, work, log, comp = case
    comp.write_text(comp_line(1, "FAILED") + comp_line(2, "COMPLETED"))
    rc, out = check(work, comp, log)
    assert rc == 1 and "SLURM job 1: FAILED, not COMPLETED" in out
    comp.write_text(comp_line(2, "COMPLETED"))
    rc, out = check(work, comp, log)
    assert rc == 1 and "SLURM job 1: not in the jobcomp file" in out


def test_cancelled_job(case):
    _, work, log, comp = case
    rc, out = check(work, comp, log, cancelled="1")
    assert rc == 1 and "SLURM job 1: COMPLETED, not CANCELLED" in out
    comp.write_text(comp_line(1, "CANCELLED") + comp_line(2, "COMPLETED"))
    assert check(work, comp, log, cancelled="1")[0] == 0
    rc, out = check(work, comp, log, cancelled="7")
    assert rc == 1 and "cancelled SLURM job 7 is in none of the logs" in out


def test_missing_slurm_log_refused(case):
    _, work, log, comp = case
    os.remove(work / ".snakemake/slurm_logs/rule_profiles/2.log")
    rc, out = check(work, comp, log)
    assert rc == 1 and "SLURM log .snakemake/slurm_logs/rule_profiles/2.log missing" in out


def test_stray_cluster_job_refused(case):
    _, work, log, comp = case
    comp.write_text(comp.read_text() + comp_line(3, "COMPLETED"))
    rc, out = check(work, comp, log)
    assert rc == 1 and "SLURM ran jobs no log names: 3" in out


def test_empty_log_refused(case):
    _, work, log, comp = case
    log.write_text("Building DAG of jobs...\n")
    rc, out = check(work, comp, log)
    assert rc == 1 and "no jobs at all" in out
