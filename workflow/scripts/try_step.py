#!/usr/bin/env python3
"""Runs one analysis command and records how it went instead of failing the workflow.

    try_step.py STATUS LOG -- COMMAND ARGS...

Writes COMMAND's output to LOG and one line to STATUS: "ok" or "failed (exit N): <last line
of the error output>". Always exits 0, so that a collapse that does not converge or a
prediction without a solution shows up in the report as such and the other results are still
drawn. Exits 2 only on a bad call of this script itself.
"""
import subprocess
import sys


def main(argv):
    if len(argv) < 4 or argv[2] != "--":
        print("try_step.py: error: usage: try_step.py STATUS LOG -- COMMAND ARGS...",
              file=sys.stderr)
        return 2
    status, log, cmd = argv[0], argv[1], argv[3:]
    with open(log, "w") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        try:
            p = subprocess.run(cmd, stdout=f, stderr=subprocess.PIPE, text=True)
            err, rc = p.stderr, p.returncode
        except OSError as e:
            err, rc = str(e), 127
        f.write(err)
    lines = [x for x in err.strip().splitlines() if x.strip()]
    with open(status, "w") as f:
        if rc == 0:
            f.write("ok\n")
        else:
            f.write(f"failed (exit {rc}): {lines[-1] if lines else 'no error output'}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
