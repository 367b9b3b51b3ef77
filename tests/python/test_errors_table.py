"""Every row of docs/ERRORS.md: exit status 2, exactly the message the table shows, no
traceback, and no output left looking complete."""
import os
import re

import h5py
import pytest

import error_cases as ec

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def table():
    """{case id: message} from docs/ERRORS.md."""
    rows = {}
    with open(os.path.join(ROOT, "docs", "ERRORS.md")) as f:
        for line in f:
            m = re.match(r"\| \d+ \| `[^`]+` \| `.*` \| `(.*)` \|  <!-- (\w+) -->$", line)
            if m:
                rows[m.group(2)] = m.group(1)
    return rows


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("errors"))
    ec.make_fixtures(d)
    return d


def test_table_has_every_case_and_30_rows():
    rows = table()
    assert len(ec.CASES) >= 30
    assert sorted(rows) == sorted(c[0] for c in ec.CASES)


@pytest.mark.parametrize("case", ec.CASES, ids=[c[0] for c in ec.CASES])
def test_error_row(case, folder):
    cid, where, args, expected = case
    before = {p: os.path.getmtime(os.path.join(folder, p)) for p in os.listdir(folder)
              if os.path.isfile(os.path.join(folder, p))}
    rc, last, err = ec.run_case(case, folder)
    assert "Traceback" not in err, err
    assert rc == 2, err
    assert last == table()[cid]
    if expected is not None:
        assert last == expected
    for out in ec.outputs_of(case):
        path = os.path.join(folder, out)
        if not os.path.isfile(path):
            continue
        if out in before:  # an existing file (resume cases) is left as it was
            assert os.path.getmtime(path) == before[out], f"{out} was modified"
            continue
        try:
            with h5py.File(path, "r", swmr=True) as f:
                assert f.attrs.get("run_status") != "complete", f"{out} looks complete"
        except OSError:
            pass  # not even an HDF5 file: cannot be mistaken for a result


@pytest.mark.parametrize("case", ec.SWEEP_CASES, ids=[c[0] for c in ec.SWEEP_CASES])
def test_sweep_names_the_option(case):
    # The sweep's one-line message names the option (or the parameter it sets).
    message = table()[case[0]]
    assert any(name in message for name in ec.SWEEP_NAMES[case[0]]), message


@pytest.mark.parametrize("case", ec.SWEEP_LEGAL_CASES, ids=[c[0] for c in ec.SWEEP_LEGAL_CASES])
def test_sweep_legal_extremes_run(case, folder):
    # The extremes the sweep leaves out of the table are legal: they run to the end.
    rc, _, err = ec.run_case(case, folder)
    assert rc == 0, err
    assert "Traceback" not in err
