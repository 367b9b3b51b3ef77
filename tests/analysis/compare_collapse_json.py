#!/usr/bin/env python3
"""Compares two collapse JSON files value by value (relative tolerance), keys present in both;
prints 'collapse JSON equal (N values)' or the differing keys and exits 1."""
import json
import math
import sys


def flat(d, p=""):
    if isinstance(d, dict):
        return {k2: v2 for k, v in d.items() for k2, v2 in flat(v, f"{p}/{k}").items()}
    if isinstance(d, list):
        return {k2: v2 for i, v in enumerate(d) for k2, v2 in flat(v, f"{p}[{i}]").items()}
    return {p: d}


def main(a, b, rtol=1e-9):
    x, y = flat(json.load(open(a))), flat(json.load(open(b)))
    bad = []
    for k in sorted(set(x) & set(y)):
        u, v = x[k], y[k]
        if isinstance(u, float) and isinstance(v, float):
            if not (u == v or (math.isnan(u) and math.isnan(v)) or abs(u - v) <= rtol * abs(v)):
                bad.append(f"{k}: {u} vs {v}")
        elif u != v:
            bad.append(f"{k}: {u!r} vs {v!r}")
    if bad:
        print("collapse JSON differ:\n  " + "\n  ".join(bad))
        return 1
    print(f"collapse JSON equal ({len(set(x) & set(y))} values)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
