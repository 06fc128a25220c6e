"""Start-up benchmarks (``cli.*``): whole ``btstudio`` processes, timed from outside.

Goals (issue 11): ``btstudio validate`` on one small tree <= 0.5 s, ``btstudio --help``
<= 0.2 s. Each figure is the median wall time of a fresh interpreter running the command
(``python -c`` calling :func:`btstudio.cli.main.main`). The baseline is the same command
with the eager imports forced first, i.e. the start-up before commands imported only what
they use (numba, which the compiled kernels of sim, steering and anim import, and the
scipy modules that navigation, perception, the radar and the spine imported at the top).
``--help`` imported only the parser before too, so its baseline is the floor instead: a
bare interpreter (``python -c pass``); its ratio (< 1) says how much of the start-up is
Python's own. ratio = baseline time / ours.

``cli.sim_cold`` (issue 10: <= 20 s) is the first ``btstudio sim --seconds 1`` after
install: a fresh, empty ``NUMBA_CACHE_DIR``, so every kernel the run touches is compiled;
its baseline is the warm run (the same cache, kernels loaded from disk; <= 3 s), and the
ratio (< 1) is the share of the cold start that is not compilation; ``.one_process`` is
the cold run compiling in one process (the warm-up's child switched off). ``.cpu`` figures are
the process's user + system CPU time, the figure a loaded machine distorts least.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.project_files import TREES_DIR

SMALL_TREE = TREES_DIR / "example_patrol.yaml"
EAGER = "import numba, scipy.linalg, scipy.ndimage, scipy.sparse.csgraph, scipy.spatial\n"


def _program(argv: Sequence[str], prelude: str = "") -> list[str]:
    """A fresh interpreter that runs ``prelude`` and then ``btstudio ARGV``."""
    code = (
        f"{prelude}import sys\nfrom btstudio.cli.main import main\nsys.exit(main({list(argv)!r}))\n"
    )
    return [sys.executable, "-c", code]


def _wall_seconds(command: list[str]) -> float:
    return _timed(command)[0]


def _timed(
    command: list[str], env: dict[str, str] | None = None, timeout: float = 120
) -> tuple[float, float]:
    """Wall seconds and user + system CPU seconds of one run of ``command``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode != 0:
        raise RuntimeError(f"{command[-1].splitlines()[-1]}: exit {result.returncode}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, cpu


def _figure(
    ctx: BenchContext, name: str, argv: Sequence[str], baseline: tuple[str, list[str]], goal: str
) -> Record:
    """Ours and the baseline in turn (so drift of a shared machine hits both alike), each
    the median of whole-process runs after one warm-up run of each."""
    ours_cmd, base_cmd = _program(argv), baseline[1]
    for command in (ours_cmd, base_cmd):  # warm the file cache and the bytecode
        _wall_seconds(command)
    ours, base = [], []
    for _ in range(5 if ctx.quick else 11):
        ours.append(_wall_seconds(ours_cmd))
        base.append(_wall_seconds(base_cmd))
    t, b = statistics.median(ours), statistics.median(base)
    return Record(name, t * 1000, "ms", baseline[0], b * 1000, b / t, goal)


@benchmark("cli.startup")
def bench_startup(ctx: BenchContext) -> Iterator[Record]:
    validate = ["validate", str(SMALL_TREE)]
    eager = ("eager imports", _program(validate, EAGER))
    yield _figure(ctx, "cli.validate_small_tree", validate, eager, "<= 500 ms")
    bare = ("bare python", [sys.executable, "-c", "pass"])
    yield _figure(ctx, "cli.help", ["--help"], bare, "<= 200 ms")


@benchmark("cli.sim_cold")
def bench_sim_cold(ctx: BenchContext) -> Iterator[Record]:
    """``btstudio sim --seconds 1`` on an empty kernel cache (each repeat a new one) and,
    as the baseline, warm on the cache the cold run filled (medians).

    ``cli.sim_cold.one_process`` is the same cold run with the two-process compile
    switched off (``BTSTUDIO_KERNEL_WARMUP=0``), run in turn with it; its ratio is the
    wall-time gain of :mod:`btstudio.engine.kernel_warmup` (the CPU stays the same)."""
    from btstudio.engine.kernel_warmup import SWITCH

    command = _program(["sim", "--seconds", "1"])
    cold_wall, cold_cpu, warm_wall, warm_cpu, one_wall, one_cpu = [], [], [], [], [], []
    for _ in range(1 if ctx.quick else 3):
        with tempfile.TemporaryDirectory(prefix="btstudio-numba-") as cache:
            env = {**os.environ, "NUMBA_CACHE_DIR": cache}
            wall, cpu = _timed(command, env, timeout=900)
            cold_wall.append(wall)
            cold_cpu.append(cpu)
            for _ in range(2):
                wall, cpu = _timed(command, env, timeout=900)
                warm_wall.append(wall)
                warm_cpu.append(cpu)
        with tempfile.TemporaryDirectory(prefix="btstudio-numba-") as cache:
            env = {**os.environ, "NUMBA_CACHE_DIR": cache, SWITCH: "0"}
            wall, cpu = _timed(command, env, timeout=900)
            one_wall.append(wall)
            one_cpu.append(cpu)
    cw, ww = statistics.median(cold_wall), statistics.median(warm_wall)
    cc, wc = statistics.median(cold_cpu), statistics.median(warm_cpu)
    ow, oc = statistics.median(one_wall), statistics.median(one_cpu)
    yield Record("cli.sim_cold", cw, "s", "warm", ww, ww / cw, "<= 20 s (warm <= 3 s)")
    yield Record("cli.sim_cold.cpu", cc, "s", "warm", wc, wc / cc)
    yield Record("cli.sim_cold.one_process", ow, "s", "two processes", cw, ow / cw)
    yield Record("cli.sim_cold.one_process.cpu", oc, "s", "two processes", cc, oc / cc)
