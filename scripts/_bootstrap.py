"""Finds the built densus module for the scripts in scripts/ before anything imports numpy.

The module is compiled for one interpreter (CMake's Python_EXECUTABLE, /usr/bin/python3 by
tools/setup.sh). A script started through `#!/usr/bin/env python3` may get another one (a
pyenv python3 first on PATH, without numpy): then it re-executes itself with the right one.
An unbuilt checkout gets one line saying what to do, never a traceback.
"""
import glob
import os
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_REEXEC = "DENSUS_REEXEC_FROM"


def _fail(message):
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(2)


def built_interpreter(build):
    """The interpreter the module was built for, from the build's CMake cache (or None)."""
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith("Python_EXECUTABLE:"):
                    return line.split("=", 1)[1].strip() or None
    except OSError:
        pass
    return None


def ensure_densus():
    """Puts the module on sys.path; re-executes with the right interpreter or exits 2."""
    build = os.environ.get("DENSUS_BUILD", os.path.join(_ROOT, "build"))
    path = os.environ.get("DENSUS_PYTHONPATH", os.path.join(build, "python"))
    if not glob.glob(os.path.join(path, "densus", "_densus*.so")):
        _fail("densus is not built: run `bash tools/setup.sh` "
              f"(no compiled module in {os.path.join(path, 'densus')})")
    sys.path.insert(0, path)
    try:
        import numpy  # noqa: F401
        import densus._densus  # noqa: F401
        return
    except ImportError as e:
        error = e
    target = built_interpreter(build)
    # Once only (the variable guards against a loop): the same binary started differently
    # (e.g. with -S, or from a virtual environment) may also lack numpy.
    if target and os.path.exists(target) and _REEXEC not in os.environ:
        os.environ[_REEXEC] = sys.executable
        os.execv(target, [target, os.path.abspath(sys.argv[0]), *sys.argv[1:]])
    _fail(f"densus cannot be imported by {sys.executable} ({error}); it was built for "
          f"{target or 'another interpreter'}: run the script with that interpreter or "
          "rebuild with `bash tools/setup.sh`")
