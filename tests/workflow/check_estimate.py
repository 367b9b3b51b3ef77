"""The cost estimate a config's header states is the one `snakemake -n` prints
(workflow/scripts/cost_estimate.py from the run table and the measured costs).

    check_estimate.py SNAKEMAKE WORKFLOW_DIR CONFIG WORKDIR [--config KEY=VALUE ...]
"""
import re
import subprocess
import sys


def main():
    snakemake, wf, cfg, work, *extra = sys.argv[1:]
    with open(cfg) as f:
        header = [line for line in f if line.startswith("# estimate: ")]
    if len(header) != 1:
        print(f"{cfg}: no single '# estimate: ' line in its header")
        return 1
    stated = header[0][2:].strip()
    r = subprocess.run([snakemake, "--dry-run", "--cores", "1", "--snakefile", f"{wf}/Snakefile",
                        "--configfile", cfg, "--directory", work, *extra],
                       capture_output=True, text=True)
    printed = re.findall(r"^estimate: .*$", r.stderr + r.stdout, re.M)
    if r.returncode != 0 or not printed:
        print(r.stderr[-2000:])
        return 1
    got = printed[0].split(" (measured costs")[0]
    if got != stated:
        print(f"{cfg} states\n  {stated}\nbut snakemake -n prints\n  {got}\n"
              "(update the header after changing the config or the measured costs)")
        return 1
    print(f"{cfg}: {got}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
