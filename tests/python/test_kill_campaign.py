"""Scaled-down kill campaign (tools/kill_campaign.py): a few SIGKILLs at random moments,
inside a checkpoint write and inside a snapshot append; each resumed run is bit-identical to
the uninterrupted one. As root also a full disk and a read-only folder (small tmpfs)."""
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def test_kill_campaign_small(tmp_path):
    args = [sys.executable, os.path.join(ROOT, "tools", "kill_campaign.py"), "--runs", "3",
            "--workdir", str(tmp_path), "--seed", "7"]
    if os.geteuid() == 0:
        args.append("--disk")
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "all checks passed" in r.stdout
    assert r.stdout.count("bit-identical") >= 3
