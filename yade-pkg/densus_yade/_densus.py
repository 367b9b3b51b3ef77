"""Finds the densus Python module (built into <repo>/build/python) for a yade script."""
import os
import sys


def _import():
    try:
        import densus  # noqa: F401  (PYTHONPATH already has it)
    except ImportError:
        here = os.path.dirname(os.path.abspath(__file__))
        build = os.environ.get("DENSUS_BUILD", os.path.join(here, "..", "..", "build"))
        sys.path.insert(0, os.path.join(build, "python"))
        try:
            import densus  # noqa: F401
        except ImportError as e:
            raise ImportError(
                "densus_yade needs the densus module: build it (bash tools/setup.sh) and put "
                "build/python on PYTHONPATH or set DENSUS_BUILD=<build dir>") from e
    import densus
    return densus


densus = _import()
kernels = densus._densus.kernels
