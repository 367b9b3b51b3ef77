#!/usr/bin/python3
"""Writes the table of run parameters in docs/FILE_FORMAT.md (between the two
`parameters table` markers) from their declarations in common/params/parameter_table.hpp,
as the built module exports them (tests/python/test_parameters.py checks it is current).

    /usr/bin/python3 tools/parameters_table.py      # after a build (bash tools/setup.sh)
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "FILE_FORMAT.md")
BEGIN = "<!-- parameters table: written by tools/parameters_table.py -->"
END = "<!-- end of parameters table -->"


def _default(p):
    from densus import parameters
    v = parameters.default(p["name"])
    if v is None:
        return ""
    if p["type"] == "flag":
        return "1" if v else "0"
    return v if isinstance(v, str) else f"{v:g}"


def table():
    import densus
    from densus import parameters
    rows = ["| name | type | option | default | unit | allowed | resume | meaning |",
            "|---|---|---|---|---|---|---|---|"]
    for p in densus.RUN_PARAMETERS:
        text = p["help"].format(default=parameters.default(p["name"]),
                                max_packing_phi=densus.MAX_PACKING_PHI,
                                max_rod_packing_phi=densus.MAX_ROD_PACKING_PHI)
        cells = [f"`{p['name']}`", p["type"], f"`{p['option']}`" if p["option"] else "",
                 _default(p), p["unit"], p["allowed"],
                 "may differ" if p["may_differ_on_resume"] else "same", text]
        rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows) + "\n"


def updated(doc_text):
    head, rest = doc_text.split(BEGIN + "\n", 1)
    _, tail = rest.split(END, 1)
    return head + BEGIN + "\n" + table() + END + tail


def main():
    build = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
    sys.path.insert(0, os.path.join(build, "python"))
    with open(DOC) as f:
        text = f.read()
    with open(DOC, "w") as f:
        f.write(updated(text))
    return 0


if __name__ == "__main__":
    sys.exit(main())
