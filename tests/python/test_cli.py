"""The scene scripts' shared command-line pieces (python/densus/cli.py)."""
from densus import cli


def test_shared_cpu_warning_only_when_threads_would_share_busy_cpus():
    # idle 2-core machine: 2 threads fit, no warning
    assert cli.shared_cpu_warning(2, load=0.1, cpus=2) is None
    # one thread never waits at a barrier
    assert cli.shared_cpu_warning(1, load=8.0, cpus=2) is None
    # two threads beside another busy job on 2 cores: the warning names the numbers and the fix
    w = cli.shared_cpu_warning(2, load=1.0, cpus=2)
    assert w is not None and "2 threads" in w and "load average 1.0 on 2 CPUs" in w
    assert "--threads 1" in w
    assert cli.shared_cpu_warning(4, load=3.9, cpus=8) is None
    assert cli.shared_cpu_warning(4, load=5.0, cpus=8) is not None


def test_run_size_refused_or_announced_before_packing():
    import io
    from types import SimpleNamespace

    import pytest
    args = dict(rods=False, aspect_ratio=2.0, phi=0.55, quiet=False)
    # far beyond any memory: refused by name, before the packer allocates anything
    with pytest.raises(ValueError, match=r"--n 1000000000000 is too large for this machine: "
                                         r"~1e\+12 spheres need ~3e\+06 GB"):
        cli.check_run_size(SimpleNamespace(n=10 ** 12, **args))
    # rods count their member spheres (AR 2: 3 each)
    with pytest.raises(ValueError, match=r"~3e\+12 spheres"):
        cli.check_run_size(SimpleNamespace(n=10 ** 12, **dict(args, rods=True)))
    # legal but large: memory and packing time said at the start
    out = io.StringIO()
    cli.check_run_size(SimpleNamespace(n=300000, **args), stream=out)
    line = out.getvalue()
    assert line.startswith("large run (--n 300000): ~3e+05 spheres, ~0.9 GB of memory, packing")
    # a box: the number follows from phi (mean bidisperse sphere volume 7.84)
    out = io.StringIO()
    cli.check_run_size(SimpleNamespace(n=None, **args), box=[200, 200, 200], stream=out)
    assert out.getvalue().startswith("large run (--box 200 200 200): ~5.61e+05 spheres")
    assert cli.check_run_size(SimpleNamespace(n=1000, **args), stream=out) is None
    # small runs and quiet runs print nothing
    out = io.StringIO()
    cli.check_run_size(SimpleNamespace(n=1000, **args), stream=out)
    cli.check_run_size(SimpleNamespace(n=300000, **dict(args, quiet=True)), stream=out)
    assert out.getvalue() == ""
