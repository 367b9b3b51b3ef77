#!/usr/bin/env python3
"""Reads Snakemake's own log (with the slurm executor) next to SLURM's job completion file
(slurm.conf JobCompType=jobcomp/filetxt), for tests/slurm/run_slurm.sh.

  slurm_jobs.py id LOG OUTPUT
      the SLURM job id of the job that makes OUTPUT (a path as Snakemake prints it)
  slurm_jobs.py check --jobcomp FILE --workdir DIR [--cancelled ID] LOG [LOG ...]
      every job of every LOG went to SLURM: each job Snakemake announced (a "rule X:"
      block) except the target rule `all` has a "submitted with SLURM jobid" line, the
      cluster recorded that job id as COMPLETED (the --cancelled one as CANCELLED), its
      SLURM log exists, and the cluster ran no job the logs do not name.
"""
import argparse
import os
import re
import sys

BLOCK = re.compile(r"^(local)?rule (\w+):$")
SUBMIT = re.compile(r"^Job (\d+) has been submitted with SLURM jobid (\d+) \(log: (.+)\)\.?$")


def parse_log(path):
    """Jobs announced in a Snakemake log: {jobid: (rule, local, outputs)}, and the
    submissions {jobid: (slurm id, slurm log)}."""
    jobs, submitted = {}, {}
    block = None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            m = BLOCK.match(line)
            if m:
                block = dict(rule=m.group(2), local=bool(m.group(1)), output=[])
                continue
            if block is not None:
                s = line.strip()
                if s.startswith("output:"):
                    block["output"] = [x.strip() for x in s[len("output:"):].split(",")]
                elif s.startswith("jobid:"):
                    jobs[int(s.split()[1])] = (block["rule"], block["local"], block["output"])
                    block = None
                elif not line.startswith(" "):
                    block = None
            m = SUBMIT.match(line.strip())
            if m:
                submitted[int(m.group(1))] = (m.group(2), m.group(3))
    return jobs, submitted


def read_jobcomp(path):
    """{slurm id: (name, state)} from a jobcomp/filetxt file (one 'Key=Value ...' line a job)."""
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            kv = dict(x.split("=", 1) for x in line.split() if "=" in x)
            if "JobId" in kv:
                out[kv["JobId"]] = (kv.get("Name", ""), kv.get("JobState", ""))
    return out


def cmd_id(log, output):
    jobs, submitted = parse_log(log)
    for jobid, (_, _, outs) in jobs.items():
        if output in outs and jobid in submitted:
            print(submitted[jobid][0])
            return 0
    print(f"slurm_jobs: no submitted job makes {output} in {log}", file=sys.stderr)
    return 1


def cmd_check(a):
    errors = []
    comp = read_jobcomp(a.jobcomp)
    ours = set()
    n_jobs = 0
    for log in a.logs:
        jobs, submitted = parse_log(log)
        if not jobs:
            errors.append(f"{log}: no jobs at all")
        for jobid, (rule, local, _) in sorted(jobs.items()):
            if rule == "all":
                continue  # the target rule only collects inputs: it never runs anything
            n_jobs += 1
            if local:
                errors.append(f"{log}: job {jobid} ({rule}) ran locally, not on SLURM")
                continue
            if jobid not in submitted:
                errors.append(f"{log}: job {jobid} ({rule}) has no SLURM submission")
                continue
            sid, slog = submitted[jobid]
            ours.add(sid)
            want = "CANCELLED" if sid == a.cancelled else "COMPLETED"
            got = comp.get(sid, (None, "not in the jobcomp file"))[1]
            if got != want:
                errors.append(f"{log}: job {jobid} ({rule}), SLURM job {sid}: {got}, not {want}")
            if not os.path.exists(os.path.join(a.workdir, slog)):
                errors.append(f"{log}: job {jobid} ({rule}): SLURM log {slog} missing")
    if a.cancelled and a.cancelled not in ours:
        errors.append(f"the cancelled SLURM job {a.cancelled} is in none of the logs")
    if not ours:
        errors.append("no SLURM jobs in the logs")
    stray = sorted(set(comp) - ours, key=int)
    if stray:
        errors.append(f"SLURM ran jobs no log names: {' '.join(stray)}")
    for e in errors:
        print("slurm_jobs: " + e)
    if errors:
        return 1
    ids = sorted(ours, key=int)
    print(f"slurm_jobs: {n_jobs} jobs in {len(a.logs)} runs, each a SLURM job "
          f"({ids[0]}..{ids[-1]}) the cluster recorded as finished, with its SLURM log")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("id")
    p.add_argument("log")
    p.add_argument("output")
    p = sub.add_parser("check")
    p.add_argument("--jobcomp", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--cancelled", default=None)
    p.add_argument("logs", nargs="+")
    a = ap.parse_args(argv)
    return cmd_id(a.log, a.output) if a.cmd == "id" else cmd_check(a)


if __name__ == "__main__":
    sys.exit(main())
