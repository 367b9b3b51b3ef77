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
