import os
import sys

# The module is built into <build>/python; ctest sets PYTHONPATH, this covers a bare pytest.
build = os.environ.get("DENSUS_BUILD", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
sys.path.insert(0, os.path.join(build, "python"))
