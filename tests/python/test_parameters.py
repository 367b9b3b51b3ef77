"""The run-parameter table (common/params/parameter_table.hpp, densus.RUN_PARAMETERS): each
parameter declared once, every name a run file records declared, and the scripts' options,
range checks and the resume check following from the table."""
import argparse
import os
import subprocess
import sys

import h5py
import pytest

import densus
from densus import cli, parameters, scenes
from densus.resume_check import check_same_run

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPTS = {"shear": os.path.join(ROOT, "scripts", "shear.py"),
           "kolmogorov": os.path.join(ROOT, "scripts", "kolmogorov.py")}


def test_each_parameter_is_declared_once():
    names = [p["name"] for p in densus.RUN_PARAMETERS]
    assert len(names) == len(set(names)), sorted(n for n in names if names.count(n) > 1)
    options = [p["option"] for p in densus.RUN_PARAMETERS if p["option"].startswith("--")
               and "/" not in p["option"]]
    assert len(options) == len(set(options))


def test_declarations_are_complete():
    for p in densus.RUN_PARAMETERS:
        assert p["help"], p["name"]
        assert p["type"] in ("real", "integer", "flag", "text", "list"), p["name"]
        lo, hi, _, _ = p["range"]
        if lo != float("-inf") or hi != float("inf") or p["choices"]:
            assert p["allowed"], f"{p['name']}: a range needs its wording for the message"
        if p["scripts"]:
            assert p["option"].startswith("--"), p["name"]


def test_undeclared_or_mistyped_name_is_refused():
    with pytest.raises(KeyError, match="'mu_q' is not declared"):
        parameters.record(dict(mu_p=0.2, mu_q=0.3))
    with pytest.raises(TypeError, match="seed"):
        parameters.record(dict(seed=1.5))
    assert parameters.record(dict(mu_p=0.2, seed=3, rods=True, flow="sinusoidal"))


def _run(tmp_path, *args, script="shear"):
    out = str(tmp_path / f"{script}.h5")
    r = subprocess.run([sys.executable, SCRIPTS[script], *args, "--quiet", "--threads", "1",
                        "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.parametrize("args,script", [
    (["--n", "20", "--phi", "0.3", "--strain", "0.001"], "shear"),
    (["--n", "10", "--rods", "--aspect-ratio", "1.5", "--phi", "0.3", "--strain", "0.001"],
     "shear"),
    (["--n", "20", "--phi", "0.3", "--strain", "0.001", "--pressure", "0.5",
      "--viscous-number", "0.01"], "shear"),
    (["--box", "8", "16", "8", "--phi", "0.3", "--strain", "0.001"], "kolmogorov"),
])
def test_every_recorded_attribute_is_declared_with_its_type(tmp_path, args, script):
    """What the scenes, scenes.run and the writer put in /parameters is all declared."""
    stored_types = {"real": "f", "integer": "i", "flag": "i", "text": "str", "list": "list"}
    with h5py.File(_run(tmp_path, *args, script=script), "r") as f:
        for name, value in f["parameters"].attrs.items():
            p = parameters.declared(name)
            kind = stored_types[p["type"]]
            if kind == "str":
                assert isinstance(value, (str, bytes)), name
            elif kind == "list":
                assert len(value) >= 1, name
            else:
                assert value.dtype.kind == kind, (name, value.dtype)


def test_analysis_reads_declared_absent_values():
    assert parameters.declared("flow")["absent_text"] == "unknown"
    assert parameters.declared("eta")["absent"] == 1.0
    assert parameters.declared("radius_small")["absent"] == densus.RADIUS_SMALL
    assert parameters.declared("mu_p")["absent"] is None  # NaN in C++: not recorded


def test_engine_constants_are_the_table_defaults():
    assert parameters.default("k_n") == parameters.default("k_t") == densus.CONTACT_STIFFNESS
    assert densus.HookeanContact().k_n == densus.CONTACT_STIFFNESS
    assert parameters.default("radius_large") == densus.RADIUS_SMALL * densus.SIZE_RATIO
    pack = densus.random_packing(phi=0.3, n=20, seed=1)
    assert sorted(set(pack.radius)) == [densus.RADIUS_SMALL,
                                        densus.RADIUS_SMALL * densus.SIZE_RATIO]


def _parser():
    ap = argparse.ArgumentParser()
    cli.add_common_arguments(ap, "x.h5")
    return ap


def test_common_options_follow_from_the_table():
    ap = _parser()
    actions = {a.option_strings[0]: a for a in ap._actions if a.option_strings}
    for p in densus.RUN_PARAMETERS:
        if "common" not in p["scripts"].split():
            continue
        a = actions.pop(p["option"])
        expected = parameters.default(p["name"])
        if p["type"] == "flag":
            assert a.default is False  # store_true (--no-log-term switches log_term off)
        else:
            assert a.default == expected, p["name"]
        if p["choices"]:
            assert tuple(a.choices) == parameters.choices(p["name"])
        assert a.help.replace("%%", "%") == p["help"].format(
            default=expected, max_packing_phi=densus.MAX_PACKING_PHI,
            max_rod_packing_phi=densus.MAX_ROD_PACKING_PHI)
    # what is left are the options that set no run parameter
    assert set(actions) == {"-h", "--threads", "--out", "--resume", "--compress", "--quiet"}


@pytest.mark.parametrize("script", ["shear", "kolmogorov"])
def test_script_options_follow_from_the_table(script):
    text = subprocess.run([sys.executable, SCRIPTS[script], "--help"], capture_output=True,
                          text=True, check=True).stdout
    for p in densus.RUN_PARAMETERS:
        words = p["scripts"].split()
        if "common" in words or script in words:
            assert p["option"] in text, (script, p["option"])
    for p in densus.RUN_PARAMETERS:
        if p["scripts"] and script not in p["scripts"] and "common" not in p["scripts"]:
            assert f"{p['option']} " not in text, (script, p["option"])


def test_range_checks_use_the_table_wording():
    with pytest.raises(ValueError, match=r"^--sort-every = -1 is invalid: must be >= 0 "):
        cli.apply_common_arguments(_parser().parse_args(["--sort-every", "-1"]))
    with pytest.raises(ValueError, match=r"^--seed = -1 is invalid: must be in \[0, 2\^64\)$"):
        cli.apply_common_arguments(_parser().parse_args(["--seed", "-1"]))
    with pytest.raises(ValueError, match=r"^barostat_strain = 0 is invalid: must be in \(0, "
                                         r"1000\] \(strain units\)$"):
        scenes.shear_scene(phi=0.3, mu_p=0.2, n=20, pressure=1.0, viscous_number=0.01,
                           barostat_strain=0)


def _stored_run(tmp_path):
    """A run file whose /parameters hold one value of every declared parameter."""
    values = {}
    for p in densus.RUN_PARAMETERS:
        values[p["name"]] = {"real": 0.5, "integer": 3, "flag": True, "text": "a",
                             "list": None}[p["type"]]
    values = {k: v for k, v in values.items() if v is not None}
    out = str(tmp_path / "run.h5")
    with h5py.File(out, "w") as f:
        g = f.create_group("parameters")
        for k, v in values.items():
            g.attrs[k] = int(v) if isinstance(v, bool) else v
    return out, values


def test_resume_check_follows_from_the_table(tmp_path):
    out, values = _stored_run(tmp_path)
    check_same_run(out, values)  # the same run
    changed = {"real": 0.25, "integer": 4, "flag": False, "text": "b"}
    for p in densus.RUN_PARAMETERS:
        if p["type"] == "list":
            continue
        new = dict(values, **{p["name"]: changed[p["type"]]})
        if p["may_differ_on_resume"]:
            check_same_run(out, new)
            continue
        option = f" ({p['option']})" if p["option"] else ""
        with pytest.raises(ValueError, match="^--resume: " + p["name"] + option.replace(
                "(", r"\(").replace(")", r"\)") + " = "):
            check_same_run(out, new)


def test_resume_names_the_option_before_derived_values(tmp_path):
    out, values = _stored_run(tmp_path)
    # a new seed also changes the packing's numbers: the message names the option
    new = dict(values, seed=9, packing_min_gap=0.1, phi=0.1)
    with pytest.raises(ValueError, match=r"^--resume: seed \(--seed\) = 9 differs"):
        check_same_run(out, new)


def test_file_format_table_is_current():
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import parameters_table
    with open(parameters_table.DOC) as f:
        text = f.read()
    assert text == parameters_table.updated(text), \
        "docs/FILE_FORMAT.md: rerun /usr/bin/python3 tools/parameters_table.py"


# Python API arguments that are recorded under another name.
_API_NAMES = {"phi": "phi_target", "pressure": "pressure_target",
              "viscous_number": "viscous_number_target"}


@pytest.mark.parametrize("function", [scenes.shear_scene, scenes.kolmogorov_scene,
                                      scenes.dense_packing])
def test_api_defaults_are_the_table_defaults(function):
    import inspect
    checked = 0
    for arg, p in inspect.signature(function).parameters.items():
        name = _API_NAMES.get(arg, arg)
        if p.default is inspect.Parameter.empty or name not in parameters.TABLE:
            continue
        if name == "shear_rate" and function is scenes.dense_packing:
            continue  # the compression's own rate, not a run's
        assert p.default == parameters.default(name), (function.__name__, arg)
        checked += 1
    assert checked >= 8
