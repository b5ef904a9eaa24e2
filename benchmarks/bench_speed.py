"""Speed from the first keystroke (issue 11): every figure as a ratio taken in this run.

Run with ``make bench`` or ``.venv/bin/python benchmarks/bench_speed.py [--quick]``.
Nothing here asserts; each line prints the figure, the ratio and the target.  The
machine is shared and noisy, so every ratio compares two things timed in this run
(medians of 5 for the short ones).
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PY = sys.executable
CLI = str(Path(PY).with_name("parachute"))


def _wall(cmd, reps=5, env=None) -> float:
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, env=env)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def _line(what: str, value: str, ratio: float | None, target: str) -> None:
    r = "" if ratio is None else f"{ratio:7.2f} x"
    print(f"{what:<58} {value:>12} {r:>10}   target {target}")


def startup() -> None:
    t_np = _wall([PY, "-c", "import numpy"])
    t_pkg = _wall([PY, "-c", "import parachute"])
    t_help = _wall([CLI, "--help"])
    _line("python -c 'import numpy' (the yardstick)", f"{t_np:.3f} s", 1.0, "")
    _line("python -c 'import parachute'", f"{t_pkg:.3f} s", t_pkg / t_np, "<= 2.5 x numpy")
    _line("parachute --help", f"{t_help:.3f} s", t_help / t_np, "<= 2.5 x numpy")


def setup_and_command(n: int = 1000) -> None:
    from parachute.studies import ensemble
    from parachute.integrate import fast
    from parachute.model.dynamics import Model
    from parachute.systems.presets import get_preset
    from parachute.integrate.simulate import initial_state

    pr = get_preset("mars-ringsail")
    draws = ensemble.draw(pr, n, seed=1)
    ensemble.pack_runs(draws.iloc[:5], pr)
    ts = []
    for _ in range(5):
        t0 = time.perf_counter()
        y0s, ps, aps, eps, _ = ensemble.pack_runs(draws, pr)
        ts.append(time.perf_counter() - t0)
    t_setup = statistics.median(ts)
    # the one-at-a-time set-up it replaces: a Model, a pack and a stability analysis per draw
    t0 = time.perf_counter()
    for _, row in draws.iloc[:100].iterrows():
        params = pr.params.replace(**{k: float(v) for k, v in row.items() if k in pr.params.to_dict()})
        fast.pack(Model(params, None, pr.environment(params).scaled(float(row["density_scale"]))))
        initial_state(pr, params)
        ensemble.packing.start_stability(params, float(row["density_scale"]))
    t_one = (time.perf_counter() - t0) * n / 100
    _line(f"set-up of {n} draws, vectorized", f"{t_setup * 1e3:.1f} ms", None, "< 50 ms")
    _line(f"  against one at a time (100 timed, scaled to {n})", f"{t_one * 1e3:.0f} ms", t_one / t_setup, "")
    fast.solve_many(y0s[:2], ps[:2], aps[:2], eps[:2], 400.0, 0.05)
    t0 = time.perf_counter()
    fast.solve_many(y0s, ps, aps, eps, 400.0, 0.05)
    t_int = time.perf_counter() - t0
    t_cmd = _wall([CLI, "montecarlo", "--preset", "mars-ringsail", "--n", str(n), "--seed", "1", "--json"], reps=3)
    _line(f"integration of {n} Mars descents, both cores", f"{t_int:.3f} s", 1.0, "")
    _line(f"parachute montecarlo --n {n}, whole command", f"{t_cmd:.3f} s", t_cmd / t_int, "<= 4 x integration")


def cold_compile() -> None:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        code = "from parachute.integrate import fast; fast.warm()"
        t0 = time.perf_counter()
        subprocess.run([PY, "-c", code], check=True, env=env)
        t_cold = time.perf_counter() - t0
        t_warm = _wall([PY, "-c", code], reps=3, env=env)
    _line("first compile of the fast path (empty numba cache)", f"{t_cold:.1f} s", t_cold / t_warm, "")
    _line("  the same with the cache make venv leaves", f"{t_warm:.2f} s", 1.0, "")


def scale(sizes=(1000, 10_000, 100_000)) -> None:
    from parachute.studies import ensemble

    ensemble.montecarlo("mars-ringsail", 10, seed=1)
    rates = {}
    for n in sizes:
        t0 = time.perf_counter()
        ensemble.montecarlo("mars-ringsail", n, seed=1)
        rates[n] = n / (time.perf_counter() - t0)
    for n in sizes:
        _line(f"ensemble.montecarlo n = {n}", f"{rates[n]:.0f} run/s", rates[n] / rates[sizes[0]],
              "within 15 % of the 1k rate")  # fmt: skip
    n = sizes[-1]
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    subprocess.run([CLI, "montecarlo", "--preset", "mars-ringsail", "--n", str(n), "--seed", "1", "--json"],
                   check=True, capture_output=True)  # fmt: skip
    peak = max(before, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1024
    _line(f"peak memory of parachute montecarlo --n {n}", f"{peak:.0f} MiB", None, "< 1024 MiB")


def dask(n: int = 4000) -> None:
    try:
        from distributed import LocalCluster
    except ImportError:  # pragma: no cover
        print("dask.distributed not installed: skipped")
        return
    from parachute.studies import ensemble

    pr = "mars-ringsail"
    d = ensemble.draw(pr, n, seed=2)
    ensemble.run(d.iloc[:4], pr)
    t0 = time.perf_counter()
    ensemble.run(d, pr, chunk=500)
    t_thr = time.perf_counter() - t0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        ensemble.run(d.iloc[:4], pr, scheduler=cl.scheduler_address)  # workers load the cache
        t0 = time.perf_counter()
        ensemble.run(d, pr, scheduler=cl.scheduler_address, chunk=500)
        t_dask = time.perf_counter() - t0
    _line(f"{n} runs, threads (both cores)", f"{n / t_thr:.0f} run/s", 1.0, "")
    _line(f"{n} runs, Dask LocalCluster of 2 workers", f"{n / t_dask:.0f} run/s", t_thr / t_dask, "")


def two_body(n: int = 200) -> None:
    """The 9-DoF ensemble (issue 16) against the 6-DoF one, and compiled against reference."""
    from parachute.studies import ensemble

    rates = {}
    for pr in ("mars-ringsail", "mars-ringsail-9dof"):
        d = ensemble.draw(pr, n, seed=3)
        ensemble.run(d.iloc[:2], pr)
        t0 = time.perf_counter()
        ensemble.run(d, pr)
        rates[pr] = n / (time.perf_counter() - t0)
    d = ensemble.draw("mars-ringsail-9dof", 4, seed=3)
    t0 = time.perf_counter()
    ensemble.run(d, "mars-ringsail-9dof", method="reference")
    ref = 4 / (time.perf_counter() - t0)
    r6, r9 = rates["mars-ringsail"], rates["mars-ringsail-9dof"]
    _line(f"{n} Mars runs, 6-DoF, compiled", f"{r6:.0f} run/s", 1.0, "")
    _line(f"{n} Mars runs, 9-DoF (two-body), compiled", f"{r9:.1f} run/s", r9 / r6, "")
    _line("  9-DoF on the reference path (solve_ivp, 4 runs)", f"{ref:.2f} run/s", ref / r9, "")
    _line("  so the compiled 9-DoF path is faster by", "", r9 / ref, "")


def main() -> None:
    quick = "--quick" in sys.argv
    print(f"{'figure':<58} {'value':>12} {'ratio':>10}")
    startup()
    setup_and_command()
    if not quick:
        cold_compile()
    scale((1000, 10_000) if quick else (1000, 10_000, 100_000))
    two_body(50 if quick else 200)
    if not quick:
        dask()


if __name__ == "__main__":
    main()
