"""The run parameters, as declared once in common/params/parameter_table.hpp (seen here as
densus.RUN_PARAMETERS): the scene scripts' options, the checks of their ranges, the names a
scene may record in /parameters and what --resume may change all follow from that table, so
that a parameter added or changed there is added or changed everywhere."""
import math

from . import _densus as core

TABLE = {p["name"]: p for p in core.RUN_PARAMETERS}  # in declaration order

# Options the resume check names, in the table's order (a user's options come first there).
OPTIONS = {name: p["option"] for name, p in TABLE.items() if p["option"]}
# Recorded but allowed to differ on --resume (how long to run, how often to checkpoint...).
MAY_DIFFER = {name for name, p in TABLE.items() if p["may_differ_on_resume"]}

# Values the help texts refer to ({max_packing_phi:.3f} ...).
_HELP_VALUES = dict(max_packing_phi=core.MAX_PACKING_PHI,
                    max_rod_packing_phi=core.MAX_ROD_PACKING_PHI)


def declared(name):
    """The declaration of `name` (a dict of the table's fields); KeyError names it."""
    try:
        return TABLE[name]
    except KeyError:
        raise KeyError(f"run parameter {name!r} is not declared in "
                       "common/params/parameter_table.hpp") from None


def default(name):
    """The declared default, typed as the option gives it: float, int, bool, str or None."""
    p = declared(name)
    if p["type"] == "text":
        return p["default_text"] or None
    v = p["default"]
    if v is None:
        return None
    if p["type"] == "integer":
        return int(v)
    if p["type"] == "flag":
        return bool(v)
    return v


def choices(name):
    return tuple(declared(name)["choices"].split())


def in_range(name, value):
    """Whether `value` has the declared type and lies in the declared range."""
    p = declared(name)
    if p["type"] == "text":
        return value in choices(name) if p["choices"] else isinstance(value, str)
    if p["type"] == "integer":
        if not isinstance(value, int) or isinstance(value, bool):
            return False
    elif not isinstance(value, (int, float)) or not math.isfinite(value):
        return False
    lo, hi, lo_open, hi_open = p["range"]
    return (value > lo if lo_open else value >= lo) and (value < hi if hi_open else value <= hi)


def check(name, value, label=None):
    """Raises ValueError "<label> = <value> is invalid: must be <allowed>" when `value` is out
    of the declared range (label: the API argument or --option the user gave)."""
    if not in_range(name, value):
        raise ValueError(f"{label or name} = {value!r} is invalid: must be "
                         f"{declared(name)['allowed']}")


def check_option(args, name):
    """check() of an option's parsed value (skipped when not given), named by its option."""
    p = declared(name)
    value = getattr(args, _dest(p))
    if value is not None:
        check(name, value, p["option"])


def _dest(p):
    return p["option"].lstrip("-").replace("-", "_")


def add_option(ap, name, default=None):
    """Adds the option of run parameter `name` to argparse parser or group `ap`, with the
    table's default (`default` only for a parameter whose default is the script's, such as
    --strain) and help."""
    p = declared(name)
    option = p["option"]
    assert option.startswith("--") and "/" not in option, f"{name}: no option of its own"
    if default is not None:
        assert p["default"] is None, f"{name}: the table declares its default"
    else:
        default = globals()["default"](name)
    text = p["help"].format(default=default, **_HELP_VALUES).replace("%", "%%")
    if p["type"] == "flag":
        # --no-X switches off a parameter that defaults to on
        return ap.add_argument(option, action="store_true", help=text)
    kind = {"real": float, "integer": int, "text": str}[p["type"]]
    extra = dict(choices=choices(name)) if p["choices"] else {}
    return ap.add_argument(option, type=kind, default=default, help=text, **extra)


def record(parameters):
    """Checks that every name a scene records in /parameters is declared with a value of the
    declared type; returns `parameters` unchanged."""
    types = {"real": (float, int), "integer": (int,), "flag": (bool,), "text": (str,),
             "list": (list, tuple)}
    for name, value in parameters.items():
        p = declared(name)
        ok = isinstance(value, types[p["type"]])
        if p["type"] in ("real", "integer"):
            ok = ok and not isinstance(value, bool)
        if not ok:
            raise TypeError(f"run parameter {name} = {value!r} is not of its declared type "
                            f"{p['type']}")
    return parameters
